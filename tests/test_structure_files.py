"""Structures from TOML files (rocking.structure_files): each model both ways, and clear errors."""

import pytest

import rocking as R
from rocking.structure_files import STRUCTURE_KEYS, load_structure, structure_from_mapping

TOWER = """
model = "multi-mass"
B = 2.0
heights = [5.0, 10.0, 15.0]
masses = [1e5, 1e5, 1e5]
stiffnesses = [4e7, 3e7, 2e7]
zeta = [0.05, 0.03, 0.02]
"""


def test_a_tower_file_is_the_tower(tmp_path):
    path = tmp_path / "tower.toml"
    path.write_text(TOWER)
    assert load_structure(path) == R.MultiMassStructure(
        2.0, (5.0, 10.0, 15.0), (1e5,) * 3, (4e7, 3e7, 2e7), (0.05, 0.03, 0.02)
    )


@pytest.mark.parametrize(
    "values, expected",
    [
        (dict(model="flexible", H=10.0, B=2.0, omega_n=8.0), R.FlexibleStructure(10.0, 2.0, 8.0, 0.05)),
        (
            dict(model="flexible", p=1.0, alpha=0.15, omega_n_over_p=10.0, zeta=0.02, g=9.8),
            R.FlexibleStructure.from_dimensionless(1.0, 0.15, 10.0, 0.02, 9.8),
        ),
        (dict(model="rigid", H=10.0, B=2.0), R.RigidBlock(10.0, 2.0)),
        (dict(model="rigid-block", p=1.2, alpha=0.2), R.RigidBlock.from_dimensionless(1.2, 0.2, "rectangular")),
        (dict(model="linear", omega_n=6.0, zeta=0.0), R.LinearOscillator(6.0, 0.0)),
        (
            dict(
                model="multi-mass",
                p=1.0,
                alpha=0.2,
                mass_ratios=[0.5, 0.5],
                height_ratios=[0.5, 1.5],
                stiffness_ratios=[400.0, 300.0],
            ),
            R.MultiMassStructure.from_dimensionless(1.0, 0.2, [0.5, 0.5], [0.5, 1.5], [400.0, 300.0], 0.05),
        ),
    ],
)
def test_every_model_both_ways(values, expected):
    assert structure_from_mapping(values) == expected
    assert set(values) <= STRUCTURE_KEYS[values["model"]]


@pytest.mark.parametrize(
    "values, message",
    [
        (dict(model="tower", B=1.0), "model must be one of"),
        (dict(H=10.0, B=2.0), "model must be one of"),
        (dict(model="flexible", H=10.0, B=2.0, omega_n=8.0, mass=3.0), "mass is not a key of a flexible"),
        (dict(model="flexible", H=10.0, B=2.0), "needs exactly one of"),
        (dict(model="flexible", H=10.0, B=2.0, omega_n=8.0, p=1.0), "needs exactly one of"),
        (dict(model="rigid", H="ten", B=2.0), "H must be a number"),
        (dict(model="rigid", H=-1.0, B=2.0), "H must be a finite number > 0"),
        (
            dict(model="multi-mass", B=2.0, heights=[5.0, 10.0], masses=[1e5], stiffnesses=[4e7, 3e7]),
            "one entry per mass",
        ),
        (dict(model="linear", omega_n=[1.0, 2.0]), "wrong form|must be"),
    ],
)
def test_bad_structures_are_clear_value_errors(values, message):
    with pytest.raises(ValueError, match=message):
        structure_from_mapping(values, source="structure file 'x.toml'")


def test_bad_files_are_clear_value_errors(tmp_path):
    with pytest.raises(ValueError, match="cannot read the structure file"):
        load_structure(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("model = flexible\n")
    with pytest.raises(ValueError, match="not valid TOML"):
        load_structure(bad)
