"""DDS domain ids of the test's own, claimed as tests/support/harness.cpp claims them: even ids
2..200 (a domain's ports overrun into the next id's), each held with an exclusive lock on
$TMPDIR/evo-test-domains/<id>.lock while this process lives, so concurrent tests never share
one."""
import fcntl
import os
import tempfile

_held = []  # the open lock files: closing one (or exiting) releases its id


def claim(count):
    locks = os.path.join(tempfile.gettempdir(), "evo-test-domains")
    os.makedirs(locks, exist_ok=True)
    first = os.getpid() % 100
    ids = []
    for k in range(100):
        if len(ids) == count:
            break
        domain = 2 + 2 * ((first + k) % 100)
        f = open(os.path.join(locks, f"{domain}.lock"), "a+")
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            f.close()
            continue
        _held.append(f)
        ids.append(domain)
    if len(ids) < count:
        raise RuntimeError(f"no {count} free DDS domain ids in {locks}")
    return ids
