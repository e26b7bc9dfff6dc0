"""The one rejection-test helper every test module shares: a call must raise a given error type whose
message starts with a given text (plain text, compared as written: no regular expression).

    from rejections import each_rejection, rejects

    REJECTED = {"degree negative": (lambda: f(-1), ValueError, "degree: need an integer >= 0")}

    @each_rejection(REJECTED)
    def test_rejects_bad_input(call, error, start):
        rejects(call, error, start)

``tests/`` is on ``sys.path`` (pytest's ``pythonpath`` setting in pyproject.toml), so this imports from any
test folder.
"""

from __future__ import annotations

from collections.abc import Callable

import pytest


def rejects(call: Callable[[], object], error: type[BaseException], start: str) -> BaseException:
    """Assert that ``call()`` raises ``error`` (or a subclass) with a message starting with ``start``;
    return the exception."""
    with pytest.raises(error) as caught:
        call()
    message = str(caught.value)
    assert message.startswith(start), f"{type(caught.value).__name__} says {message!r}, expected it to start with {start!r}"
    return caught.value


def each_rejection(cases: dict[str, tuple[Callable[[], object], type[BaseException], str]]):
    """``pytest.mark.parametrize`` over ``{case name: (call, error, start of the message)}``: the test
    receives ``call``, ``error`` and ``start``."""
    return pytest.mark.parametrize("call, error, start", list(cases.values()), ids=list(cases))
