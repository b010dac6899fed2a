"""airtube's version, from the VERSION file at the top of the tree (the one source: CMake reads
it for the package and the C++ programs): what every script's --version prints after its name.
"""
import os

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def version():
    """The version, e.g. "0.2.0"."""
    with open(os.path.join(ROOT, "VERSION")) as f:
        return f.read().strip()


def add_option(parser):
    """--version on an argparse parser: prints "PROGRAM VERSION" and exits 0."""
    parser.add_argument("--version", action="version", version=f"%(prog)s {version()}",
                        help="print the program's version and exit")
