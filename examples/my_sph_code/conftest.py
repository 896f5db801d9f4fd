"""Lets `import my_sph` work whichever directory pytest starts from (the repository root in CI)."""
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).parent))
