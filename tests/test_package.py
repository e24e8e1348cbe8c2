"""Tests of the package-level set-up in wearlib/__init__.py (the numba cache keyed on the source)."""

import os

import numba

import wearlib


def test_numba_cache_folder_is_keyed_on_the_package_source():
    folder = wearlib._numba_cache_dir()
    assert folder == wearlib._numba_cache_dir()  # deterministic
    assert os.path.basename(folder).startswith(f"{wearlib.__version__}-")
    if "NUMBA_CACHE_DIR" in os.environ and os.environ["NUMBA_CACHE_DIR"] == folder:
        assert numba.config.CACHE_DIR == folder


def test_cache_key_changes_when_a_source_file_changes(tmp_path, monkeypatch):
    package = tmp_path / "wearlib"
    package.mkdir()
    source = (os.path.dirname(wearlib.__file__))
    # the key is computed over the files beside __init__.py: emulate with a copy of __init__ and one module
    (package / "__init__.py").write_text(open(os.path.join(source, "__init__.py")).read())
    (package / "kernel.py").write_text("x = 1\n")
    monkeypatch.setattr(wearlib, "__file__", str(package / "__init__.py"))
    before = wearlib._numba_cache_dir()
    (package / "kernel.py").write_text("x = 2\n")
    assert wearlib._numba_cache_dir() != before
