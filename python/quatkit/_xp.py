"""Arrays of other libraries in, the same kind of array out (DLPack, on the CPU).

quatkit's kernels read and write numpy buffers. A call given arrays of another library (torch,
JAX, array-api-strict: anything with ``__dlpack__``) views them as numpy arrays through DLPack
(``np.from_dlpack``: no copy when the layout is one numpy can view, which is any strided CPU
array), runs the numpy function unchanged, and hands every array of the result back to the
input's library with its ``from_dlpack`` (again a view of the result's buffer), with the dtype
kept: float32 in, float32 out. Objects of the ``quatkit.transform`` classes made from such
arrays remember the library, and their methods return its arrays.

The rules for mixing kinds in one call are those of scipy's ``Rotation`` under
``SCIPY_ARRAY_API=1``: the call's kind is that of its arrays of another library (or of its
objects made from them); numpy arrays, Python scalars and sequences beside them are taken as
they are, as scipy takes them through the kind's ``asarray`` (``r.apply([1, 0, 0])`` on a torch
rotation gives a tensor); arrays of two other libraries in one call are the TypeError of
``array_namespace`` ("Multiple namespaces for array inputs"); a call with no array of another
library is the numpy call itself.

An array on an accelerator is refused with one line naming its device: quatkit computes on the
CPU, and a silent copy to the host (and back) would hide the cost.

The numpy path pays a wrapper of the function's own signature that tests each argument's type
(:func:`kinded`): about 0.1 us.
"""

from __future__ import annotations

import functools
import inspect
import sys
from typing import Any, Callable, Dict, Tuple

import numpy as np

# The types that never call for a conversion; the quatkit.transform classes join them (the
# classes themselves: objects of another library's kind are of subclasses, see `_tagged`).
# Lists and tuples are not among them: they may hold such objects (``concatenate``).
_PLAIN = {np.ndarray, float, int, bool, str, type(None), type, np.float64, slice}

# DLPack's device types (dlpack.h, DLDeviceType), for the error's text.
_DEVICES = {
    1: "cpu",
    2: "cuda",
    3: "cuda_host",
    4: "opencl",
    7: "vulkan",
    8: "metal",
    9: "vpi",
    10: "rocm",
    11: "rocm_host",
    12: "ext_dev",
    13: "cuda_managed",
    14: "oneapi",
    15: "webgpu",
    16: "hexagon",
    17: "maia",
}
_CPU = 1


def _is_foreign(x: Any) -> bool:
    return hasattr(x, "__dlpack__") and not isinstance(x, np.ndarray)


def namespace(x: Any):
    """The array library of ``x`` (a module with ``from_dlpack``)."""
    xp = getattr(x, "_xp", None)
    if xp is not None:
        return xp
    get = getattr(x, "__array_namespace__", None)
    if get is not None:
        return get()
    root = type(x).__module__.split(".")[0]
    if root == "torch":
        return sys.modules["torch"]
    raise TypeError(f"quatkit cannot return arrays of kind {type(x).__name__} (no namespace)")


def _on_cpu(x: Any) -> None:
    """Nothing for an array in CPU memory; the one-line error naming the device otherwise."""
    dev, dev_id = x.__dlpack_device__()
    if int(dev) != _CPU:
        name = _DEVICES.get(int(dev), f"device type {int(dev)}")
        raise ValueError(
            f"quatkit computes on the CPU; this {type(x).__name__} is on {name}:{dev_id} "
            "(move it to the CPU first)"
        )


def to_numpy(x: Any) -> np.ndarray:
    """A CPU array of another library as a numpy view of its buffer (DLPack, no copy)."""
    _on_cpu(x)
    try:
        return np.from_dlpack(x)
    except (BufferError, RuntimeError, TypeError) as e:
        raise TypeError(f"a {type(x).__name__} quatkit cannot view: {e}") from None


def _name(xp) -> str:
    return getattr(xp, "__name__", repr(xp))


def _collect(values, kinds: Dict[str, Any]) -> None:
    for v in values:
        cls = v.__class__
        if cls in (list, tuple):
            _collect(v, kinds)
        elif getattr(v, "_xp", None) is not None or _is_foreign(v):
            if _is_foreign(v):
                _on_cpu(v)
            xp = namespace(v)
            kinds[_name(xp)] = xp


def _in(v: Any, xp):
    """An argument as the numpy function takes it."""
    cls = v.__class__
    if cls in (list, tuple):
        return cls(_in(e, xp) for e in v)
    if getattr(v, "_xp", None) is not None:
        return _untagged(v)
    if _is_foreign(v):
        return to_numpy(v)
    return v


def _out(r: Any, xp):
    """A result in the caller's kind."""
    cls = r.__class__
    if cls is np.ndarray:
        try:
            return xp.from_dlpack(r)
        except (BufferError, RuntimeError, TypeError, ValueError):
            return xp.from_dlpack(np.ascontiguousarray(r))
    if isinstance(r, np.generic):
        return xp.asarray(r)
    if cls is tuple or cls is list:
        return cls(_out(e, xp) for e in r)
    if cls in _CLASSES:
        return _retagged(r, xp)
    if hasattr(r, "__next__"):
        return (_out(e, xp) for e in r)
    return r


def _kind(args: Tuple, kw: dict):
    """The one library of the arrays among the arguments (numpy when there are none)."""
    kinds: Dict[str, Any] = {}
    _collect(args, kinds)
    _collect(kw.values(), kinds)
    if len(kinds) > 1:
        raise TypeError(f"Multiple namespaces for array inputs: {set(kinds)}")
    return next(iter(kinds.values()), np)


def _call(fn: Callable, args: Tuple, kw: dict):
    xp = _kind(args, kw)
    if xp is np:
        return fn(*args, **kw)
    new = tuple(_in(a, xp) for a in args)
    r = fn(*new, **{k: _in(v, xp) for k, v in kw.items()})
    for old, twin in zip(args, new):
        if twin is not old and twin.__class__ in _CLASSES:
            _copy_state(twin, old)  # a method that changed its object (__setitem__)
    return _out(r, xp)


def kinded(fn: Callable) -> Callable:
    """``fn`` (a function of numpy arrays) taking and returning other libraries' arrays.

    The wrapper has ``fn``'s own signature (made from it, so that a numpy call costs one
    Python call and a type test per argument, about 0.1 us, not the tuple and dict of a
    ``*args, **kw`` wrapper); a signature it cannot copy gets the general wrapper.
    """
    try:
        sig = inspect.signature(fn)
    except (TypeError, ValueError):
        sig = None
    params = list(sig.parameters.values()) if sig else []
    simple = sig is not None and all(
        p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY) for p in params
    )
    if not simple:
        return _general(fn)
    env: Dict[str, Any] = {"_fn": fn, "_P": _PLAIN, "_call": _call}
    heads, calls, star = [], [], False
    for k, p in enumerate(params):
        if p.kind is p.KEYWORD_ONLY and not star:
            heads.append("*")
            star = True
        if p.default is p.empty:
            heads.append(p.name)
        else:
            env[f"_d{k}"] = p.default
            heads.append(f"{p.name}=_d{k}")
        calls.append(p.name if p.kind is p.POSITIONAL_OR_KEYWORD else f"{p.name}={p.name}")
    names = [p.name for p in params]
    test = " and ".join(f"{n}.__class__ in _P" for n in names) or "True"
    pos = [p.name for p in params if p.kind is p.POSITIONAL_OR_KEYWORD]
    kws = [p.name for p in params if p.kind is p.KEYWORD_ONLY]
    src = (
        f"def {fn.__name__}({', '.join(heads)}):\n"
        f"    if {test}:\n"
        f"        return _fn({', '.join(calls)})\n"
        f"    return _call(_fn, ({''.join(n + ', ' for n in pos)}), "
        f"{{{', '.join(repr(n) + ': ' + n for n in kws)}}})\n"
    )
    exec(compile(src, f"<kinded {fn.__qualname__}>", "exec"), env)
    return functools.wraps(fn)(env[fn.__name__])


def _general(fn: Callable) -> Callable:
    @functools.wraps(fn)
    def call(*args, **kw):
        for a in args:
            if a.__class__ not in _PLAIN:
                return _call(fn, args, kw)
        for a in kw.values():
            if a.__class__ not in _PLAIN:
                return _call(fn, args, kw)
        return fn(*args, **kw)

    return call


def _kinded_init(fn: Callable) -> Callable:
    @functools.wraps(fn)
    def init(self, *args, **kw):
        xp = _kind(args, kw)
        if xp is np:
            return fn(self, *args, **kw)
        fn(self, *(_in(a, xp) for a in args), **{k: _in(v, xp) for k, v in kw.items()})
        self.__class__ = _tagged(type(self), xp)  # a new object: no one else holds it

    return init


# ---- the classes of quatkit.transform -----------------------------------------------------------

_CLASSES: set = set()
_TAGGED: Dict[Tuple[type, str], type] = {}
_SKIP = {"__init__", "__len__", "__bool__", "__repr__", "__getstate__", "__setstate__"}


def _slots(cls: type):
    return [s for c in cls.__mro__ for s in getattr(c, "__slots__", ())]


def _copy_state(src, dst) -> None:
    for s in _slots(type(src)):
        if hasattr(src, s):
            setattr(dst, s, getattr(src, s))
    if hasattr(src, "__dict__") and hasattr(dst, "__dict__"):
        dst.__dict__.update(src.__dict__)


def _untagged(obj):
    """The object as its numpy class sees it: a twin of the base class over the same state."""
    base = type(obj).__mro__[1]
    twin = object.__new__(base)
    _copy_state(obj, twin)
    return twin


def _retagged(obj, xp):
    """A new object of ``xp``'s kind over ``obj``'s state (``obj``, which the numpy code may
    still hold, keeps its class)."""
    twin = object.__new__(_tagged(type(obj), xp))
    _copy_state(obj, twin)
    return twin


def _public(self, name: str):
    """Attribute access on an object of another kind: its public arrays, properties and
    objects (``Slerp.times``, ``RigidTransform.rotation``) in that kind."""
    v = object.__getattribute__(self, name)
    if name[0] != "_" and (v.__class__ is np.ndarray or v.__class__ in _CLASSES):
        return _out(v, type(self)._xp)
    return v


def _restore(obj, library: str):
    """Unpickling: the numpy object (pickled as its class pickles it), then its kind, by the
    library's import name."""
    import importlib

    return _retagged(obj, importlib.import_module(library))


def _reduce(self):
    return (_restore, (_untagged(self), _name(type(self)._xp)))


def _tagged(cls: type, xp) -> type:
    """The subclass of ``cls`` whose objects hold arrays of ``xp``'s kind (no new state: the
    same layout, so that an object made by ``cls`` can take it as its ``__class__``)."""
    key = (cls, _name(xp))
    sub = _TAGGED.get(key)
    if sub is None:
        ns = {
            "__slots__": (),
            "_xp": xp,
            "__module__": cls.__module__,
            "__getattribute__": _public,
            "__reduce__": _reduce,
        }
        sub = type(cls.__name__, (cls,), ns)
        sub.__qualname__ = cls.__qualname__
        _TAGGED[key] = sub
    return sub


def kinded_class(cls: type) -> type:
    """Makes every public method of ``cls`` (and its constructors) take and return other
    libraries' arrays, in place; the numpy calls are unchanged."""
    cls._xp = None
    _CLASSES.add(cls)
    _PLAIN.add(cls)
    for name, attr in list(vars(cls).items()):
        if name in _SKIP and name != "__init__":
            continue
        if name.startswith("_") and not (name.startswith("__") and name.endswith("__")):
            continue
        if name == "__init__":
            setattr(cls, name, _kinded_init(attr))
        elif isinstance(attr, staticmethod):
            setattr(cls, name, staticmethod(kinded(attr.__func__)))
        elif isinstance(attr, classmethod):
            setattr(cls, name, classmethod(kinded(attr.__func__)))
        elif callable(attr) and name.startswith("__") and name not in _DUNDERS:
            continue
        elif callable(attr):
            setattr(cls, name, kinded(attr))
    return cls


# The special methods that take or return arrays or objects.
_DUNDERS = {"__mul__", "__pow__", "__getitem__", "__setitem__", "__iter__", "__call__"}
