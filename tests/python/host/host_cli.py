"""sat-host's main() called in-process, its output taken from pytest's capsys: the one way the
host tests run the tool."""
from sat_tools.host import cli


def run(capsys, *argv):
    """sat-host argv -> (exit code, stdout, stderr)."""
    code = cli.main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err
