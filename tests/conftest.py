import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
os.environ.setdefault("MAVLINK20", "1")

# a fresh compiled-table cache per test session: the compiler itself is what the tests check,
# and the vehicles / GCS processes the tests start share it through the environment
import tempfile  # noqa: E402

os.environ["FORMATION_CACHE_DIR"] = tempfile.mkdtemp(prefix="formation-cache-")

# property tests replay the same examples everywhere: derandomized (per test), and no example
# database, so a failure found on one machine is not replayed first on it alone
from hypothesis import settings as _hypothesis_settings  # noqa: E402

_hypothesis_settings.register_profile("repeatable", database=None)
_hypothesis_settings.load_profile("repeatable")
