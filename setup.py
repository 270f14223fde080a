"""The one build step pyproject.toml cannot declare: a wheel records the commit it was built from.

`eval/_build.py` (GIT_COMMIT) is written into the wheel's build tree, never into the source tree, so that
runs from an installed wheel name their commit as runs from a clone do (eval.runner.provenance).
"""

import subprocess
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py


def _commit() -> str | None:
    try:
        return subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True, check=True,
                              cwd=Path(__file__).resolve().parent).stdout.strip() or None
    except (OSError, subprocess.CalledProcessError):
        return None


class BuildWithCommit(build_py):
    def run(self):
        super().run()
        target = Path(self.build_lib) / "eval" / "_build.py"
        target.write_text(f'"""Written when this package was built (setup.py)."""\n\nGIT_COMMIT = {_commit()!r}\n')


setup(cmdclass={"build_py": BuildWithCommit})
