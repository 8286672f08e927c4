"""Plugin registry: entry-point discovery through pluggy, lazy import of implementations.

A distribution declares ``[project.entry-points.selros] NAME = "pkg.module"``; the
module implements the ``selros_plugins`` hook and returns :class:`PluginSpec` entries
whose ``target`` ("pkg.module:Class") is imported only when a recipe uses it, so
listing plugins never imports torch or litellm (nor numpy or pydantic).

The module may declare ``SELROS_PLUGIN_API``: the plugin-API version (or versions) it
was written for; without it, API 1. A module written for another version than the
core's :data:`PLUGIN_API_VERSION` is not registered and is listed as broken.

Name clashes (two distributions registering the same kind and name) follow one rule:

- a plugin is always reachable by its qualified name ``DISTRIBUTION:NAME``;
- the plain ``NAME`` goes to the built-in plugin (a distribution of the SeLRoS
  project, :data:`BUILTIN_DISTRIBUTIONS`) when one has that name; the others are
  shadowed;
- when no built-in has the name and several distributions do, the plain name is
  refused with an error naming the qualified names.

``selros plugins`` (and ``--json``) shows every winner, what it shadowed and every
refused name.
"""

from __future__ import annotations

import difflib
import functools
import importlib
import importlib.metadata
import inspect
import re
import types
import typing
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import pluggy

from . import hookspecs
from .errors import SelrosError, short_repr
from .hookspecs import PLUGIN_API_VERSION

if TYPE_CHECKING:
    from pydantic import BaseModel, ValidationError

    from .interfaces import Plugin

ENTRY_POINT_GROUP = "selros"
KINDS = ("segmenter", "detector", "interpreter", "labeler", "backend", "merger", "environment", "dataset",
         "map-reader", "exporter", "command")
"""Plugin kinds, in the order of :data:`selros_core.interfaces.KINDS` (which maps each to its base class)."""
BUILTIN_DISTRIBUTIONS = frozenset({
    "selros-core", "selros-segmenters", "selros-semantic", "selros-datasets", "selros-environments",
    "selros-detectors", "selros-litellm", "selros-ai2thor", "selros-ros",
})
"""The distributions of the SeLRoS project: their plugin names are never taken by another distribution."""
IN_PROCESS = "in-process"


@dataclass(frozen=True)
class PluginSpec:
    kind: str
    name: str
    target: str
    summary: str = ""
    distribution: str = field(default="", compare=False)

    @property
    def qualified_name(self) -> str:
        """``DISTRIBUTION:NAME``, which names this plugin whatever else is installed."""
        return f"{self.distribution}:{self.name}"


@dataclass
class BrokenPlugin:
    entry_point: str
    distribution: str
    error: str


@dataclass
class NameClash:
    """Several distributions register one (kind, name): who won it (None: nobody, the name is refused)."""

    kind: str
    name: str
    winner: PluginSpec | None
    shadowed: list[PluginSpec]


def canonical_distribution(name: str) -> str:
    """A distribution name as packaging normalises it (``Selros_Semantic`` -> ``selros-semantic``)."""
    return re.sub(r"[-_.]+", "-", name).lower()


def _distribution_name(distribution: importlib.metadata.Distribution | None) -> str:
    """The canonical name of an entry point's distribution, from its folder name where it has one.

    Reading ``.name`` parses the METADATA file of every distribution, the largest part of
    discovering the entry points.
    """
    if distribution is None:
        return "?"
    return canonical_distribution(getattr(distribution, "_normalized_name", None) or distribution.name)


def declared_api(plugin: object) -> tuple[int, ...]:
    """The plugin-API versions a hook module was written for (``SELROS_PLUGIN_API``; absent: 1)."""
    declared = getattr(plugin, "SELROS_PLUGIN_API", 1)
    versions = tuple(declared) if isinstance(declared, (tuple, list)) else (declared,)
    if not versions or not all(isinstance(v, int) and not isinstance(v, bool) for v in versions):
        raise ValueError(f"SELROS_PLUGIN_API must be an integer or a tuple of integers, got {declared!r}")
    return versions


class Registry:
    """Every registered plugin by kind and name."""

    def __init__(self, load_entry_points: bool = True) -> None:
        self._manager = pluggy.PluginManager(hookspecs.PROJECT)
        self._manager.add_hookspecs(hookspecs)
        self._distribution_of: dict[int, str] = {}
        self._load_broken: list[BrokenPlugin] = []
        self._hook_broken: list[BrokenPlugin] = []
        self._specs: dict[tuple[str, str], PluginSpec] | None = None
        self._qualified: dict[tuple[str, str], PluginSpec] = {}
        self._clashes: list[NameClash] = []
        self._classes: dict[tuple[str, str], type[Plugin]] = {}
        self._added: dict[tuple[str, str], object] = {}
        if load_entry_points:
            self._load_entry_points()

    def _load_entry_points(self) -> None:
        for entry_point in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP):
            distribution = _distribution_name(entry_point.dist)
            try:
                module = entry_point.load()
            except Exception as error:  # a broken plugin must not break unrelated ones
                self._load_broken.append(BrokenPlugin(entry_point.value, distribution,
                                                      f"{type(error).__name__}: {error}"))
                continue
            self.register(module, distribution=distribution, where=entry_point.value)

    def register(self, plugin: object, distribution: str = IN_PROCESS, where: str = "") -> None:
        """Register a hook implementation (a module or any object with ``selros_plugins``).

        A plugin written for another plugin-API version is not registered; it is listed in ``broken``.
        """
        if self._manager.is_registered(plugin):
            return
        distribution = canonical_distribution(distribution)
        where = where or getattr(plugin, "__name__", repr(plugin))
        try:
            versions = declared_api(plugin)
        except ValueError as error:
            self._load_broken.append(BrokenPlugin(where, distribution, str(error)))
            return
        if PLUGIN_API_VERSION not in versions:
            wanted = " or ".join(str(v) for v in versions)
            self._load_broken.append(BrokenPlugin(where, distribution, (
                f"written for plugin API {wanted}, but this selros-core provides plugin API {PLUGIN_API_VERSION}; "
                f"install a version of {distribution} made for API {PLUGIN_API_VERSION}, or a selros-core that "
                f"provides API {wanted}")))
            return
        self._manager.register(plugin)
        if not self._manager.get_hookcallers(plugin) and callable(getattr(plugin, "selros_plugins", None)):
            self._manager.unregister(plugin)
            self._load_broken.append(BrokenPlugin(where, distribution, (
                "its selros_plugins function is not marked @hookimpl (from selros_core.hookspecs import hookimpl), "
                "so it registers nothing")))
            return
        self._distribution_of[id(plugin)] = distribution
        self._specs = None

    def add(self, kind: str, name: str, cls: type[Plugin], summary: str = "") -> None:
        """Register one class in-process, for embedding and tests.

        Adding a name again replaces the class added before. A name a built-in plugin has
        stays the built-in's (the rule for every clash, see the module docstring): the added
        class is then reachable as ``in-process:NAME``, and ``selros plugins`` lists it as shadowed.
        """
        from .interfaces import KINDS as BASE_CLASSES

        if kind not in BASE_CLASSES:
            raise SelrosError(f"unknown plugin kind {kind!r}; valid kinds: {', '.join(KINDS)}")
        base = BASE_CLASSES[kind]
        if not (isinstance(cls, type) and issubclass(cls, base)):
            raise SelrosError(f"{kind} plugin {name!r} must be a class subclassing selros_core.{base.__name__}, "
                              f"got {short_repr(cls, 60)}")
        holder = types.SimpleNamespace()
        spec = PluginSpec(kind, name, f"{cls.__module__}:{cls.__qualname__}", summary or (cls.__doc__ or "").strip())

        @hookspecs.hookimpl
        def selros_plugins() -> list[PluginSpec]:
            return [spec]

        holder.selros_plugins = selros_plugins
        previous = self._added.pop((kind, name), None)
        if previous is not None:
            self._manager.unregister(previous)
        self._added[(kind, name)] = holder
        self._classes[(kind, f"{IN_PROCESS}:{name}")] = cls
        self.register(holder)

    def _collect(self) -> None:
        """Gather every hook's entries and resolve the plain names (see the module docstring)."""
        self._hook_broken = []
        by_name: dict[tuple[str, str], list[PluginSpec]] = {}
        qualified: dict[tuple[str, str], PluginSpec] = {}
        for impl in self._manager.hook.selros_plugins.get_hookimpls():
            distribution = self._distribution_of.get(id(impl.plugin), "?")
            try:
                entries = list(impl.function())
            except Exception as error:
                self._hook_broken.append(BrokenPlugin(impl.plugin_name, distribution,
                                                      f"{type(error).__name__}: {error}"))
                continue
            for entry in entries:
                if not isinstance(entry, PluginSpec):
                    self._hook_broken.append(BrokenPlugin(
                        impl.plugin_name, distribution, f"selros_plugins returned {type(entry).__name__} "
                                                        f"{entry!r}; it must return PluginSpec entries"))
                    continue
                if entry.kind not in KINDS:
                    self._hook_broken.append(BrokenPlugin(
                        impl.plugin_name, distribution,
                        f"unknown plugin kind {entry.kind!r} for {entry.name!r}; valid kinds: {', '.join(KINDS)}"))
                    continue
                spec = PluginSpec(entry.kind, entry.name, entry.target, entry.summary, distribution)
                if (entry.kind, spec.qualified_name) in qualified:
                    self._hook_broken.append(BrokenPlugin(
                        impl.plugin_name, distribution,
                        f"registers {entry.kind} {entry.name!r} more than once; the first one is kept"))
                    continue
                qualified[(entry.kind, spec.qualified_name)] = spec
                by_name.setdefault((entry.kind, entry.name), []).append(spec)
        specs: dict[tuple[str, str], PluginSpec] = {}
        clashes = []
        for key, candidates in sorted(by_name.items()):
            candidates.sort(key=lambda spec: spec.distribution)
            if len(candidates) == 1:
                specs[key] = candidates[0]
                continue
            builtin = [spec for spec in candidates if spec.distribution in BUILTIN_DISTRIBUTIONS]
            winner = builtin[0] if len(builtin) == 1 else None
            if winner is not None:
                specs[key] = winner
            clashes.append(NameClash(*key, winner, [spec for spec in candidates if spec is not winner]))
        self._qualified = qualified
        self._clashes = clashes
        self._specs = specs

    def specs(self) -> dict[tuple[str, str], PluginSpec]:
        """The plugin each plain (kind, name) resolves to."""
        if self._specs is None:
            self._collect()
        return self._specs  # type: ignore[return-value]

    @property
    def clashes(self) -> list[NameClash]:
        """Every (kind, name) that several distributions register, and how it was resolved."""
        self.specs()
        return self._clashes

    @property
    def broken(self) -> list[BrokenPlugin]:
        """Modules that failed to load or register, and hooks that returned something unusable."""
        self.specs()
        return self._load_broken + self._hook_broken

    def report(self) -> dict[str, Any]:
        """What ``selros plugins --json`` prints: the plugins by kind, the name clashes and the broken plugins."""
        specs = self.specs()
        shadows = {(c.kind, c.name): [s.qualified_name for s in c.shadowed] for c in self.clashes if c.winner}
        plugins: dict[str, list[dict[str, Any]]] = {}
        for (kind, name), spec in sorted(specs.items()):
            plugins.setdefault(kind, []).append({
                "name": name, "qualified_name": spec.qualified_name, "distribution": spec.distribution,
                "builtin": spec.distribution in BUILTIN_DISTRIBUTIONS, "target": spec.target, "summary": spec.summary,
                "shadows": shadows.get((kind, name), [])})
        clashes = [{"kind": c.kind, "name": c.name, "winner": c.winner.qualified_name if c.winner else None,
                    "shadowed": [s.qualified_name for s in c.shadowed],
                    "rule": "the built-in plugin keeps the name" if c.winner else
                            "no built-in has the name and several distributions give it: use a qualified name"}
                   for c in self.clashes]
        return {"plugin_api": PLUGIN_API_VERSION, "plugins": plugins, "clashes": clashes,
                "broken": [vars(b) for b in self.broken]}

    def names(self, kind: str) -> list[str]:
        return sorted(name for (k, name) in self.specs() if k == kind)

    def spec(self, kind: str, name: str) -> PluginSpec:
        """The plugin a plain name or a qualified ``DISTRIBUTION:NAME`` names."""
        if kind not in KINDS:
            raise SelrosError(f"unknown plugin kind {kind!r}; valid kinds: {', '.join(KINDS)}")
        specs = self.specs()
        distribution, qualified, plain = name.rpartition(":")
        if qualified:
            name = f"{canonical_distribution(distribution)}:{plain}"
        found = specs.get((kind, name)) or self._qualified.get((kind, name))
        if found is not None:
            return found
        refused = [clash for clash in self._clashes if (clash.kind, clash.name) == (kind, name)]
        if refused:
            options = " or ".join(spec.qualified_name for spec in refused[0].shadowed)
            raise SelrosError(f"{kind} plugin name {name!r} is registered by several distributions; "
                              f"name the one you mean: {options}")
        names = self.names(kind)
        close = difflib.get_close_matches(name, names, n=1)
        guess = f" (did you mean {close[0]!r}?)" if close else ""
        if not close and (kind, name) in RECIPE_DEFAULTS_FROM:
            distribution = RECIPE_DEFAULTS_FROM[(kind, name)]
            guess = f" (it comes with {distribution}, which this registry lacks: pip install plugins/{distribution})"
        hint = "".join(f"; note: {b.entry_point} from {b.distribution} failed to load ({b.error})"
                       for b in self.broken)
        raise SelrosError(f"unknown {kind} plugin {name!r}{guess}; known {kind} plugins: "
                          f"{', '.join(names) or 'none installed'}{hint}")

    def find(self, name: str) -> PluginSpec:
        """The plugin ``NAME`` or ``KIND/NAME`` names (a name several kinds use needs its kind)."""
        kind, slash, plain = name.rpartition("/")
        if slash:
            return self.spec(kind, plain)
        found, errors = [], []
        for kind in KINDS:
            try:
                found.append(self.spec(kind, name))
            except SelrosError as error:
                if any((clash.kind, clash.name) == (kind, name) for clash in self.clashes):
                    errors.append(error)
        if len(found) == 1 and not errors:
            return found[0]
        if found or len(errors) > 1:
            kinds = [spec.kind for spec in found] + [str(error).split()[0] for error in errors]
            raise SelrosError(f"{name!r} names plugins of several kinds; write one of "
                              + ", ".join(f"{kind}/{name}" for kind in sorted(kinds)))
        if errors:
            raise errors[0]
        close = difflib.get_close_matches(name, sorted({n for kind in KINDS for n in self.names(kind)}), n=1)
        guess = f" (did you mean {close[0]!r}?)" if close else ""
        raise SelrosError(f"no plugin is named {name!r}{guess}; `selros plugins` lists every plugin by kind")

    def load_class(self, kind: str, name: str) -> type[Plugin]:
        """Import and return the class behind a plugin name."""
        from .interfaces import KINDS as BASE_CLASSES

        spec = self.spec(kind, name)
        key = (kind, spec.qualified_name)
        obj: Any = self._classes.get(key)
        if obj is None:
            module_name, _, attribute = spec.target.partition(":")
            try:
                obj = importlib.import_module(module_name)
                for part in attribute.split("."):
                    obj = getattr(obj, part)
            except Exception as error:
                raise SelrosError(
                    f"{kind} plugin {name!r} from {spec.distribution} failed to import {spec.target}: "
                    f"{type(error).__name__}: {error}") from error
        if not (isinstance(obj, type) and issubclass(obj, BASE_CLASSES[kind])):
            raise SelrosError(f"{kind} plugin {name!r} ({spec.target}) is not a subclass of selros_core.{BASE_CLASSES[kind].__name__}")
        self._classes[key] = obj
        return obj

    def create(self, kind: str, name: str, params: dict[str, Any] | None = None, where: str = "") -> Plugin:
        """Build a plugin instance from its name and recipe parameters."""
        cls = self.load_class(kind, name)
        validated = validated_params(cls.Params, params, where or f"{kind}.params")
        try:
            inspect.signature(cls).bind(validated)
        except TypeError as error:
            raise SelrosError(f"{kind} plugin {name!r} ({cls.__qualname__}) cannot be built: {error}; a plugin's "
                              "__init__ takes its validated params, e.g. def __init__(self, params=None): "
                              "super().__init__(params)") from None
        return cls(validated)


def describe_params(model: type[BaseModel], prefix: str = "") -> list[dict[str, Any]]:
    """Every parameter of a Params model: dotted name, type, default (None when required), bounds, description.

    Nested models are listed field by field under ``name.``, as ``--set`` addresses them.
    """
    from pydantic import BaseModel

    bounds = {"gt": ">", "ge": ">=", "lt": "<", "le": "<="}
    rows: list[dict[str, Any]] = []
    for name, info in model.model_fields.items():
        annotation = info.annotation
        if isinstance(annotation, type) and issubclass(annotation, BaseModel):
            rows += describe_params(annotation, f"{prefix}{name}.")
            continue
        required = info.is_required()
        default = None if required else info.get_default(call_default_factory=True)
        rows.append({
            "name": prefix + name, "type": _type_name(annotation), "required": required,
            "default": default if isinstance(default, (str, int, float, bool, list, dict, type(None))) else repr(default),
            "bounds": [f"{bounds[key]} {getattr(item, key)}" for item in info.metadata for key in bounds
                       if getattr(item, key, None) is not None],
            "description": info.description or "",
        })
    return rows


def _type_name(annotation: Any) -> str:
    if typing.get_origin(annotation) is typing.Literal:
        return "one of " + ", ".join(str(value) for value in typing.get_args(annotation))
    if isinstance(annotation, type) and not typing.get_args(annotation):
        return annotation.__name__
    return str(annotation).replace("typing.", "")


# Plugins a recipe uses when it leaves a stage out, and the distribution of this repository that
# provides each: a minimal install (the core alone) names them in its error.
RECIPE_DEFAULTS_FROM = {("segmenter", "vrf"): "selros-segmenters", ("detector", "visibility"): "selros-environments",
                        ("labeler", "hierarchical"): "selros-semantic", ("backend", "offline"): "selros-semantic"}


def validated_params(model: type[BaseModel], params: Mapping[str, Any] | None, prefix: str) -> BaseModel:
    """``params`` checked against a plugin's ``Params`` model.

    Parameters
    ----------
    model : pydantic model class
        The plugin's ``Params``.
    params : mapping or None
        The given parameters (None: every default).
    prefix : str
        Where they come from, e.g. ``segmenter.params``: the start of each problem's dotted path.

    Returns
    -------
    An instance of ``model``.

    Raises
    ------
    SelrosError
        Naming every bad key or value and what is valid (:func:`describe_validation_error`).
    """
    from pydantic import ValidationError

    try:
        strict = _strict_model(model)
        if strict is not model:
            strict.model_validate(params or {})
        return model.model_validate(params or {})
    except ValidationError as error:
        raise SelrosError(describe_validation_error(error, prefix=prefix, model=model)) from None


@functools.cache
def _strict_model(model: type[BaseModel]) -> type[BaseModel]:
    """``model``, or for a model that would ignore unknown keys (pydantic's default) a subclass that refuses
    them: a misspelt parameter is an error whatever the plugin's config; ``extra="allow"`` is respected."""
    if model.model_config.get("extra") in ("allow", "forbid"):
        return model
    from pydantic import ConfigDict

    return type(model.__name__, (model,), {"model_config": ConfigDict(extra="forbid"), "__module__": model.__module__})


def describe_validation_error(error: ValidationError, prefix: str = "", model: type[BaseModel] | None = None) -> str:
    """One clause per problem, naming the dotted path of the bad field and what is valid."""
    problems = []
    for item in error.errors():
        path = ".".join(str(part) for part in (prefix, *item["loc"]) if part != "")
        message = item["msg"].removeprefix("Value error, ")  # our validators' own sentences, as written
        parent = _model_at(model, item["loc"][:-1]) if model is not None else None
        if item["type"] == "extra_forbidden" and parent is not None:
            message = (f"unknown key; valid keys: {', '.join(parent.model_fields)}" if parent.model_fields
                       else "unknown key; this takes no parameters")
        problems.append(f"{path}: {message}")
    return "; ".join(problems)


def _model_at(model: type[BaseModel], loc: tuple) -> type[BaseModel] | None:
    """The nested pydantic model reached by following field names ``loc`` from ``model``."""
    from pydantic import BaseModel

    for part in loc:
        field_info = model.model_fields.get(str(part))
        if field_info is None:
            return None
        candidates = [field_info.annotation, *typing.get_args(field_info.annotation)]
        nested = [c for c in candidates if isinstance(c, type) and issubclass(c, BaseModel)]
        if not nested:
            return None
        model = nested[0]
    return model


_default: Registry | None = None


def default_registry() -> Registry:
    """The process-wide registry of installed plugins (built on first use)."""
    global _default
    if _default is None:
        _default = Registry()
    return _default


@contextmanager
def use_registry(registry: Registry) -> Iterator[Registry]:
    """Make ``registry`` the one :func:`default_registry` returns (recipes, the command line) inside the block."""
    global _default
    previous, _default = _default, registry
    try:
        yield registry
    finally:
        _default = previous
