"""Verification cases with analytic answers, shared by the tests and ``iceload verify``."""
