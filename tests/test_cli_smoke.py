import subprocess
import sys


def test_version_prints_package_version():
    out = subprocess.run(
        [sys.executable, "-m", "pschema", "--version"], capture_output=True, text=True, check=True
    )
    assert out.stdout.strip().startswith("pschema 0.")
