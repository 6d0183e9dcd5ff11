"""Code the tests share that is no part of the installed package (fixture-file writers, ...).

Imported as ``support.<module>``: ``tests/`` has no ``__init__.py``, so pytest (default
``prepend`` import mode) puts ``tests/`` on ``sys.path`` when it loads ``tests/conftest.py``.
"""
