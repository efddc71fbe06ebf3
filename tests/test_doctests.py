"""The examples in the docstrings run as written, each importing what it uses (a learner may copy one)."""

import doctest
import importlib
import pkgutil

import pytest

import qlearn_helpers

MODULES = sorted(m.name for m in pkgutil.walk_packages(qlearn_helpers.__path__, "qlearn_helpers.")
                 if not m.name.endswith("__main__"))


def test_the_examples_cover_the_entry_points():
    with_examples = [name for name in MODULES
                     if doctest.DocTestFinder().find(importlib.import_module(name)) and any(
                         t.examples for t in doctest.DocTestFinder().find(importlib.import_module(name)))]
    assert len(with_examples) >= 6, with_examples


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples_run_with_no_globals_given(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, extraglobs={}, globs={}, optionflags=doctest.ELLIPSIS)
    assert result.failed == 0
