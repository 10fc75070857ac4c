"""The compile watch: numba compilation is announced once, when it really happens (a cache miss),
and timed apart; a call that needs no compilation announces nothing."""
import numpy as np
from numba import njit

from rvw_framework.evaluation.compiled import watch_compilation


def _fresh_kernel():
    @njit  # defined here, so no file cache can hold it: the first call compiles
    def add_twice(a, b):
        return a + 2.0 * b
    return add_twice


def test_compilation_is_announced_once_and_timed():
    f = _fresh_kernel()
    calls = []
    with watch_compilation(lambda: calls.append(1)) as w:
        assert f(1.0, 2.0) == 5.0
        assert f(np.ones(3), np.ones(3)).tolist() == [3.0, 3.0, 3.0]  # a second specialisation
    assert calls == [1] and w.compiled and w.functions == 2 and w.seconds > 0.0
    with watch_compilation(lambda: calls.append(2)) as w2:
        assert f(2.0, 2.0) == 6.0  # compiled already: nothing to announce
    assert calls == [1] and not w2.compiled and w2.seconds == 0.0


def test_nothing_recorded_outside_the_block():
    f = _fresh_kernel()
    with watch_compilation() as w:
        pass
    f(1.0, 1.0)
    assert not w.compiled


def test_shape_error_stays_a_value_error_without_the_string_machinery():
    """rvw_framework.jit.prepare swaps numba's f-string shape message for its generic one (the
    compile-time saving); a mismatched slice assignment still raises ValueError."""
    import pytest
    from numba.core.registry import cpu_target
    from numba.np import arrayobj

    from rvw_framework.jit import prepare

    prepare()
    funcs = {t._overload_func for t in cpu_target.typing_context.resolve_value_type(
        arrayobj.raise_with_shape_context).templates}
    assert funcs == {arrayobj.ol_raise_with_shape_context_generic}

    @njit
    def assign(a, b):
        a[0:2] = b
        return a

    assert assign(np.zeros(3), np.ones(2)).tolist() == [1.0, 1.0, 0.0]
    with pytest.raises(ValueError, match="cannot assign slice from input of different size"):
        assign(np.zeros(3), np.ones(3))
