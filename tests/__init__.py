"""The aeroroof test suite. A package only so that tests import shared helpers as
``tests.support``; the test modules in unit/ and integration/ stay rootless (imported by name).
"""
