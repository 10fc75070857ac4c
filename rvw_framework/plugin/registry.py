"""The plugin manager: entry-point discovery, lookup by (kind, name), listing.

Built-in plugins (listed by the package itself in ``rvw_plugins.BUILTIN_PLUGINS``) are registered
first, third-party entry points (group ``rvw``) after them, then ``check_pending()`` catches
misspelled hooks. ``RVW_DISABLE_PLUGINS=a,b`` blocks plugins by name. A third-party plugin that fails to
import, misspells a hook or raises while listing its components is reported with a warning and
left out; the others still load.
"""
from __future__ import annotations

import importlib
import importlib.metadata as md
import inspect
import os
import warnings
from typing import Any

import pluggy

from rvw_framework.plugin import hookspecs
from rvw_framework.plugin.component import OptionError, construct, option_names
from rvw_framework.jsonsafe import json_safe
from rvw_framework.errors import RvwError, UnknownComponent
from rvw_framework.suggest import did_you_mean
from rvw_framework.plugin.component import Component, normalise_name

ENTRY_POINT_GROUP = "rvw"
BUILTIN_DISTRIBUTION = "rvw"


class RegistryError(RvwError):
    """A conflict between plugins (e.g. two components with one name)."""


class PluginWarning(UserWarning):
    """A plugin was left out (failed to load or to list its components)."""


class Registry:
    """Components of every kind from the registered plugins."""

    def __init__(self, entry_points: bool = True):
        """entry_points: discover the built-in plugins and the installed third-party ones (False: an
        empty registry, for tests that register plugins by hand)."""
        self.pm = pluggy.PluginManager("rvw")
        self.pm.add_hookspecs(hookspecs)
        self._dist: dict[str, tuple[str, str]] = {}  # plugin name -> (distribution, version)
        self._cache: dict[str, dict[str, Component]] = {}
        self.problems: list[str] = []
        for name in _disabled():
            self.pm.set_blocked(name)
        if entry_points:
            self._load_entry_points()

    # -- loading -----------------------------------------------------------------------------
    def _load_entry_points(self) -> None:
        from rvw_plugins import BUILTIN_PLUGINS

        from rvw_framework.version import __version__

        for name, module in BUILTIN_PLUGINS.items():
            if not self.pm.is_blocked(name):
                self._register_module(name, module, BUILTIN_DISTRIBUTION, __version__)
        for ep in md.entry_points(group=ENTRY_POINT_GROUP):
            if self.pm.is_blocked(ep.name) or self.pm.has_plugin(ep.name):
                continue
            dist = ep.dist.name if ep.dist is not None else "?"
            ver = ep.dist.version if ep.dist is not None else "?"
            try:
                plugin = ep.load()
            except Exception as exc:  # a broken plugin must not stop the others
                self._warn(f"plugin {ep.name!r} from {dist} {ver} failed to load: {type(exc).__name__}: {exc}")
                continue
            self.register(plugin, ep.name, distribution=dist, version=ver)
        self._check_pending()
        self._check_disabled(set(BUILTIN_PLUGINS) | {ep.name for ep in md.entry_points(group=ENTRY_POINT_GROUP)})

    def _check_disabled(self, known: set[str]) -> None:
        """Warn about names in RVW_DISABLE_PLUGINS that match no plugin (a typo disables nothing)."""
        unknown = [n for n in _disabled() if n not in known]
        if unknown:
            self._warn(f"RVW_DISABLE_PLUGINS names unknown plugin(s) {', '.join(map(repr, unknown))}, which "
                       f"disables nothing; known plugins: {', '.join(sorted(known))}")

    def _register_module(self, name: str, module: str, dist: str, ver: str) -> None:
        try:
            plugin = importlib.import_module(module)
        except Exception as exc:
            self._warn(f"plugin {name!r} ({module}) failed to import: {type(exc).__name__}: {exc}")
            return
        self.register(plugin, name, distribution=dist, version=ver)

    def _check_pending(self) -> None:
        try:
            self.pm.check_pending()
        except pluggy.PluginValidationError as exc:
            plugin_name = self.pm.get_name(exc.plugin) if exc.plugin is not None else "?"
            self._warn(f"plugin {plugin_name!r} left out: {exc}")
            if exc.plugin is not None:
                self.pm.unregister(exc.plugin)
            self._check_pending()

    def _warn(self, msg: str) -> None:
        self.problems.append(msg)
        warnings.warn(msg, PluginWarning, stacklevel=3)

    def register(self, plugin: Any, name: str | None = None, distribution: str = "", version: str = "") -> str:
        """Register a plugin (module, class or instance with ``@hookimpl`` functions); returns its name."""
        try:
            registered = self.pm.register(plugin, name=name)
        except (ValueError, pluggy.PluginValidationError) as exc:
            raise RegistryError(f"cannot register plugin {name!r}: {exc}") from exc
        if registered is None:  # blocked
            return name or ""
        pname = self.pm.get_name(plugin) or name or ""
        if not distribution:
            distribution = getattr(plugin, "__name__", type(plugin).__name__)
        self._dist[pname] = (distribution, version)
        self._cache.clear()
        return pname

    def unregister(self, name: str) -> None:
        self.pm.unregister(name=name)
        self._cache.clear()

    # -- lookup ------------------------------------------------------------------------------
    @staticmethod
    def kinds() -> list[str]:
        return list(hookspecs.KINDS)

    def components(self, kind: str) -> dict[str, Component]:
        """All components of a kind, by normalised name (aliases included), sorted by name."""
        kind = _check_kind(kind)
        if kind in self._cache:
            return self._cache[kind]
        hook = getattr(self.pm.hook, hookspecs.KINDS[kind][0])
        found: dict[str, Component] = {}
        for impl in hook.get_hookimpls():
            dist, ver = self._dist.get(impl.plugin_name, (impl.plugin_name, ""))
            try:
                records = list(impl.function() or ())
            except Exception as exc:
                self._warn(f"plugin {impl.plugin_name!r} failed to list its {kind} components: {exc}")
                continue
            for rec in records:
                if not isinstance(rec, Component):
                    self._warn(f"plugin {impl.plugin_name!r} yielded {rec!r} for {kind}, not a Component; ignored")
                    continue
                rec = Component(rec.name, rec.factory, rec.description, rec.aliases, kind,
                                impl.plugin_name, dist, ver, rec.extra)
                for key in (rec.name, *rec.aliases):
                    if key in found:
                        other = found[key]
                        raise RegistryError(
                            f"two {kind} components are named {key!r}: one from plugin "
                            f"{other.plugin!r} ({other.distribution} {other.version}), one from plugin "
                            f"{rec.plugin!r} ({rec.distribution} {rec.version}); disable one with "
                            f"RVW_DISABLE_PLUGINS"
                        )
                    found[key] = rec
        self._cache[kind] = dict(sorted(found.items()))
        return self._cache[kind]

    def names(self, kind: str) -> list[str]:
        return sorted({c.name for c in self.components(kind).values()})

    def get(self, kind: str, name: str) -> Component:
        comps = self.components(kind)
        key = normalise_name(str(name))
        if key not in comps:
            avail = ", ".join(self.names(kind)) or "(none registered)"
            hint = did_you_mean(name, comps)  # aliases count: they are accepted names
            raise UnknownComponent(f"unknown {kind} {name!r}{hint}; available: {avail}")
        return comps[key]

    def create(self, kind: str, name: str, **options: Any) -> Any:
        """Build component ``name`` of ``kind`` with its options (the constructor's keyword arguments)."""
        comp = self.get(kind, name)
        allowed = option_names(comp.factory)
        unknown: list[OptionError] = []
        if not _accepts_var_kwargs(comp.factory):
            unknown = [OptionError(key, options[key], f"not an option of {kind} {comp.name!r}"
                                   f"{did_you_mean(key, allowed)}; options: {', '.join(allowed) or '(none)'}")
                       for key in options if key not in allowed]
            options = {k: v for k, v in options.items() if k in allowed}
        # every bad option at once (OptionErrors for several), unknown keys included
        return construct(comp.factory, options, unknown)

    def list(self, kind: str | None = None) -> list[Component]:
        """Every component (one record per component, aliases folded), by kind then name."""
        out = []
        for k in ([_check_kind(kind)] if kind else self.kinds()):
            seen = set()
            for c in self.components(k).values():
                if (c.kind, c.name) not in seen:
                    seen.add((c.kind, c.name))
                    out.append(c)
        return out


#: Study sections whose slots hold components of other kinds (a kind asked for by its section's name).
_SECTION_KINDS = {
    "tps": ("tps_material (tps.material)", "thickness_law (tps.layout)", "thermal (tps.thermal)"),
    "vehicle": ("shape (vehicle.shape)",),
}


def _check_kind(kind: str) -> str:
    k = normalise_name(kind).replace("-", "_")
    if k not in hookspecs.KINDS:
        sections = _SECTION_KINDS.get(k)
        hint = (f" (the study section {k!r} holds the kinds " + ", ".join(sections) + ")" if sections
                else did_you_mean(kind, hookspecs.KINDS))
        raise UnknownComponent(f"unknown plugin kind {kind!r}{hint}; kinds: {', '.join(hookspecs.KINDS)}")
    return k


def _accepts_var_kwargs(factory: Any) -> bool:
    target = factory.__init__ if inspect.isclass(factory) else factory
    try:
        return any(p.kind == p.VAR_KEYWORD for p in inspect.signature(target).parameters.values())
    except (TypeError, ValueError):
        return True


def _disabled() -> list[str]:
    return [s.strip() for s in os.environ.get("RVW_DISABLE_PLUGINS", "").split(",") if s.strip()]


_REGISTRY: Registry | None = None


def get_registry() -> Registry:
    """The process-wide registry (built on first use)."""
    global _REGISTRY
    if _REGISTRY is None:
        _REGISTRY = Registry()
    return _REGISTRY


def reset_registry() -> None:
    """Forget the process-wide registry (the next use rediscovers plugins)."""
    global _REGISTRY
    _REGISTRY = None


def create(kind: str, name: str, **options: Any) -> Any:
    """Build a component of ``kind`` by name: ``rvw.create("atmosphere", "ussa1976")``."""
    return get_registry().create(kind, name, **options)


def plugins(kind: str | None = None) -> list[Component]:
    """Every registered component, as records (kind, name, description, plugin, distribution, version)."""
    return get_registry().list(kind)


def component_info(c: Component) -> dict[str, Any]:
    """A plain-dict description of a component for listings (``rvw plugins --json``)."""
    from rvw_framework.plugin.component import option_defaults

    return {
        "kind": c.kind,
        "name": c.name,
        "description": c.description,
        "plugin": c.plugin,
        "distribution": c.distribution,
        "version": c.version,
        "aliases": list(c.aliases),
        "options": json_safe(option_defaults(c.factory), other=repr),
    }
