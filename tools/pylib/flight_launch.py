"""The one launcher (tools/launch) as the Python tools call it."""
import os

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def in_process(program):
    """The launcher's in-process flight, with the build tree of `program` (BIN/tools/airtube-fly);
    the flight's own options follow."""
    bin_dir = os.path.dirname(os.path.dirname(os.path.abspath(program)))
    return [os.path.join(ROOT, "tools", "launch"), "--kind", "in-process", "--bin-dir", bin_dir]
