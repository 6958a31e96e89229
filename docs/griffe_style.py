"""A griffe extension that reads the project's previous docstring style (docs build only; sources untouched).

The modules in ``NUMPYDOC_MODULES`` are written in standard numpydoc (``name : type`` then an
indented description): only their Sphinx roles and bracket pairs are adapted (the last two
points below). This extension goes when every module is in numpydoc and uses Markdown roles.

The docstrings use numpy-style section headings, but write one line per item,
``name : description [unit]``, with no separate type line, and put units in square brackets.
Read literally as numpydoc, the description would be taken for a type, and the loose
``name : description`` lines of class docstrings would run together into one paragraph. So,
on the docstring text that mkdocstrings renders:

- prose after the items of such a section (a new paragraph, unindented) gets a ``Notes``
  heading, as numpydoc requires;
- inside ``Parameters`` / ``Other Parameters`` / ``Attributes`` sections, ``name : description``
  becomes the numpy form ``name`` followed by the indented description; a section already in
  the standard form (every item ``name : type`` followed by its indented description) is left
  as it is;
- elsewhere, a run of ``name : description`` lines becomes a Markdown list;
- Sphinx roles (``:func:`x` ``) become inline code;
- a space between two bracketed groups (``[a, b] [rad/s]``) becomes ``&#32;``, so that Markdown
  does not read it as a reference link.
"""

import re

import griffe

#: Modules already in standard numpydoc: their docstrings are not rewritten.
NUMPYDOC_MODULES = (
    *(
        f"rocking.{name}"
        for name in (
            "structures",
            "excitations",
            "wavelet",
            "intensity",
            "records",
            "fitting",
            "probability",
            "scaling",
            "history",
            "caches",
            "paper",
            "demo",
            "derive",
        )
    ),
    "derive",
)  # derive/ as installed, and as a folder

_SECTIONS = {"parameters", "other parameters", "attributes"}
_ITEM = re.compile(r"^(?P<name>[A-Za-z_*][\w*]*(?:\s*,\s*[A-Za-z_*][\w*]*)*(?: \[[^\]]*\])?) : (?P<desc>.*)$")
_REF = re.compile(r"\]([ \t]+)\[")
_ROLE = re.compile(r":(?:func|mod|class|meth|attr|data|obj|exc):`~?([^`]+)`")


def _is_heading(lines, k):
    nxt = lines[k + 1] if k + 1 < len(lines) else ""
    return bool(lines[k].strip()) and set(nxt.strip()) == {"-"} and not lines[k].startswith(" ")


def _standard_section(lines, start):
    """Whether the section whose items begin at ``start`` is standard numpydoc: each item line
    ``name : type`` is followed by its indented description (the project style has none)."""
    items = 0
    for k in range(start, len(lines)):
        if _is_heading(lines, k):
            break
        if _ITEM.match(lines[k]):
            nxt = lines[k + 1] if k + 1 < len(lines) else ""
            if not (nxt.startswith(" ") and nxt.strip()):
                return False
            items += 1
    return items > 0


def rewrite(text):
    lines = text.split("\n")
    out, section, in_list, standard = [], None, False, False
    for k, line in enumerate(lines):
        if _is_heading(lines, k):
            section, in_list = line.strip().lower(), False
            standard = section in _SECTIONS and _standard_section(lines, k + 2)
            out.append(line)
            continue
        if standard:
            out.append(line)
            continue
        if set(line.strip()) == {"-"} and section is not None:
            out.append(line)
            continue
        if not line.strip():
            if section is None:
                in_list = False
            out.append(line)
            continue
        m = _ITEM.match(line)
        if section in _SECTIONS and not m and not line.startswith(" ") and out and not out[-1].strip():
            out += ["Notes", "-----"]  # prose after the items: numpydoc needs a heading
            section = "notes"
        if m and section in _SECTIONS:
            out += [m["name"], "    " + m["desc"]]
        elif m and section is None:
            if not in_list and out and out[-1].strip():
                out.append("")
            out.append(f"- `{m['name']}`: {m['desc']}")
            in_list = True
        elif in_list and line.startswith(" "):
            out.append("    " + line.strip())
        else:
            if in_list and section is None:
                out.append("")
                in_list = False
            out.append(line)
    return inline("\n".join(out))


def inline(text):
    """Sphinx roles as inline code, and ``] [`` kept from reading as a Markdown reference link."""
    text = _REF.sub(lambda m: "]&#32;[", text)
    return _ROLE.sub(lambda m: f"`{m[1]}`", text)


class DocstringStyle(griffe.Extension):
    def on_instance(self, *, obj, **kwargs):
        if obj.docstring is None:
            return
        path = obj.path
        numpydoc = any(path == m or path.startswith(m + ".") for m in NUMPYDOC_MODULES)
        obj.docstring.value = inline(obj.docstring.value) if numpydoc else rewrite(obj.docstring.value)
