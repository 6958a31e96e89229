"""Run the real `rocking` command line in this process (faster than a subprocess)."""


def run(argv, capsys):
    """(exit status, stdout, stderr) of `rocking ARGV`: ValueError -> one line and status 2."""
    from rocking.cli import main

    try:
        status = main(list(argv))
    except SystemExit as exc:  # argparse usage errors
        status = exc.code
    out = capsys.readouterr()
    return status, out.out, out.err
