"""A real C importer (tests/c/caller.c) drives FlexTrip.so through dlopen: every export, NULL and foreign
pointers, illegal sequences, FMU states; under valgrind (when installed) no invalid access and no leak."""
import pathlib
import shutil
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def caller(tmp_path_factory):
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        pytest.fail("a C compiler (cc/gcc) is needed for the C-caller test")
    exe = tmp_path_factory.mktemp("c") / "caller"
    subprocess.run([cc, "-std=c11", "-Wall", "-Wextra", "-Werror", "-O1", "-g", str(ROOT / "tests/c/caller.c"),
                    "-o", str(exe), "-ldl"], check=True)
    return str(exe)


def test_c_caller(caller, unzipdir, model_description):
    so = str(pathlib.Path(unzipdir) / "binaries/linux64/FlexTrip.so")
    r = subprocess.run([caller, so, model_description.guid], capture_output=True, text=True)
    print(r.stdout, r.stderr)
    assert r.returncode == 0, r.stderr


@pytest.mark.skipif(shutil.which("valgrind") is None, reason="valgrind not installed")
def test_c_caller_under_valgrind(caller, unzipdir, model_description):
    so = str(pathlib.Path(unzipdir) / "binaries/linux64/FlexTrip.so")
    r = subprocess.run(["valgrind", "--error-exitcode=99", "--leak-check=full", "--errors-for-leak-kinds=definite",
                        "--quiet", caller, so, model_description.guid], capture_output=True, text=True)
    print(r.stdout, r.stderr)
    assert r.returncode == 0, r.stderr
