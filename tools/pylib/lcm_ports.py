"""The LCM network's UDP ports on this machine, leased so that flights never share one.

Every LCM flight on a machine talks on one multicast group, each on a UDP port of its own (on
a shared port every process reads every flight's traffic and LCM drops what overflows). A port
is leased by holding an exclusive lock (flock) on its file in LOCK_DIR for as long as the
flight runs; the lock goes with the process that holds it, whatever way it ends, so a crashed
launcher leaks nothing. The first free block is taken from FIRST_PORT up: a lone flight gets
the URL LCM's tools expect by default (lcm-spy, lcm-logger, and hil::kDefaultLcmUrl, which a
ctest holds equal to url(FIRST_PORT)).

Used by tools/launch (a flight's port), tools/lcm-lease (the LCM tests), tools/fleet (a block for a fleet) and
tools/campaign (through tools/launch).
"""
import fcntl
import os
import tempfile

GROUP = "239.255.76.67"
FIRST_PORT = 7667
# The channel prefix of a flight not given one: hil::kDefaultPrefix (a ctest holds them equal).
DEFAULT_PREFIX = "AIRTUBE_"
LAST_PORT = 8666
LOCK_DIR = os.environ.get("AIRTUBE_LCM_LOCK_DIR",
                          os.path.join(tempfile.gettempdir(), "airtube-lcm-ports"))


class LeaseError(Exception):
    pass


def url(port, ttl=0):
    return f"udpm://{GROUP}:{port}?ttl={ttl}"


class Lease:
    """`count` consecutive ports, held until close() (or the process ends)."""

    def __init__(self, ports, files):
        self.ports = ports
        self._files = files

    def urls(self, ttl=0):
        return [url(p, ttl) for p in self.ports]

    def close(self):
        for f in self._files:
            f.close()
        self._files = []

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def _lock(port):
    path = os.path.join(LOCK_DIR, f"{port}.lock")
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
    f = os.fdopen(fd, "r+")
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        f.close()
        return None
    return f


def lease(count=1):
    """The first block of `count` free consecutive ports. Raises LeaseError when none is."""
    if count < 1 or count > LAST_PORT - FIRST_PORT + 1:
        raise LeaseError(f"cannot lease {count} ports (1 to {LAST_PORT - FIRST_PORT + 1})")
    os.makedirs(LOCK_DIR, exist_ok=True)
    try:
        os.chmod(LOCK_DIR, 0o1777)  # every user's flights share the one network
    except OSError:
        pass
    port = FIRST_PORT
    while port + count - 1 <= LAST_PORT:
        held = []
        for p in range(port, port + count):
            f = _lock(p)
            if f is None:
                break
            held.append(f)
        if len(held) == count:
            return Lease(list(range(port, port + count)), held)
        for f in held:
            f.close()
        port += len(held) + 1
    raise LeaseError(f"no {count} free consecutive LCM ports in {FIRST_PORT}-{LAST_PORT} "
                     f"(locks in {LOCK_DIR})")
