"""The identity of a benchmarked build: the first 16 hex digits of its binary's SHA-256. The
resumable bench scripts (tnco_table.py, maxcut_gset.py, qubo_bqp.py) store it with each record
and reuse a record only for the same binary, so a table is never a mix of two builds and a later
build never reprints an older one's numbers."""
import hashlib

_known = {}


def binary_identity(binary):
    if binary not in _known:
        digest = hashlib.sha256()
        with open(binary, "rb") as f:
            for block in iter(lambda: f.read(1 << 20), b""):
                digest.update(block)
        _known[binary] = digest.hexdigest()[:16]
    return _known[binary]
