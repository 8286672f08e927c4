"""Plugin registry: entry-point discovery through pluggy, lazy import of implementations.

A distribution declares ``[project.entry-points.selros] NAME = "pkg.module"``; the
module implements the ``selros_plugins`` hook and returns :class:`PluginSpec` entries
whose ``target`` ("pkg.module:Class") is imported only when a recipe uses it, so
listing plugins never imports torch or litellm.
"""

from __future__ import annotations

import importlib
import importlib.metadata
import types
import typing
from dataclasses import dataclass, field
from typing import Any

import pluggy
from pydantic import BaseModel, ValidationError

from . import hookspecs
from .errors import SelrosError
from .interfaces import KINDS, Plugin

ENTRY_POINT_GROUP = "selros"


@dataclass(frozen=True)
class PluginSpec:
    kind: str
    name: str
    target: str
    summary: str = ""
    distribution: str = field(default="", compare=False)


@dataclass
class BrokenPlugin:
    entry_point: str
    distribution: str
    error: str


class Registry:
    """Every registered plugin by kind and name."""

    def __init__(self, load_entry_points: bool = True) -> None:
        self._manager = pluggy.PluginManager(hookspecs.PROJECT)
        self._manager.add_hookspecs(hookspecs)
        self._distribution_of: dict[int, str] = {}
        self.broken: list[BrokenPlugin] = []
        self._specs: dict[tuple[str, str], PluginSpec] | None = None
        self._classes: dict[tuple[str, str], type[Plugin]] = {}
        if load_entry_points:
            self._load_entry_points()

    def _load_entry_points(self) -> None:
        for entry_point in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP):
            distribution = entry_point.dist.name if entry_point.dist else "?"
            try:
                module = entry_point.load()
            except Exception as error:  # a broken plugin must not break unrelated ones
                self.broken.append(BrokenPlugin(entry_point.value, distribution, f"{type(error).__name__}: {error}"))
                continue
            self.register(module, distribution=distribution)

    def register(self, plugin: object, distribution: str = "<in-process>") -> None:
        """Register a hook implementation (a module or any object with ``selros_plugins``)."""
        if self._manager.is_registered(plugin):
            return
        self._manager.register(plugin)
        self._distribution_of[id(plugin)] = distribution
        self._specs = None

    def add(self, kind: str, name: str, cls: type[Plugin], summary: str = "") -> None:
        """Register one class in-process, for embedding and tests."""
        holder = types.SimpleNamespace()
        spec = PluginSpec(kind, name, f"{cls.__module__}:{cls.__qualname__}", summary or (cls.__doc__ or "").strip())

        @hookspecs.hookimpl
        def selros_plugins() -> list[PluginSpec]:
            return [spec]

        holder.selros_plugins = selros_plugins
        self._classes[(kind, name)] = cls
        self.register(holder)

    def specs(self) -> dict[tuple[str, str], PluginSpec]:
        if self._specs is None:
            specs: dict[tuple[str, str], PluginSpec] = {}
            for impl in reversed(self._manager.hook.selros_plugins.get_hookimpls()):
                distribution = self._distribution_of.get(id(impl.plugin), "?")
                try:
                    entries = impl.function()
                except Exception as error:
                    self.broken.append(BrokenPlugin(impl.plugin_name, distribution, f"{type(error).__name__}: {error}"))
                    continue
                for entry in entries:
                    if entry.kind not in KINDS:
                        self.broken.append(BrokenPlugin(
                            impl.plugin_name, distribution,
                            f"unknown plugin kind {entry.kind!r} for {entry.name!r}; valid kinds: {', '.join(KINDS)}"))
                        continue
                    specs[(entry.kind, entry.name)] = PluginSpec(
                        entry.kind, entry.name, entry.target, entry.summary, distribution)
            self._specs = specs
        return self._specs

    def names(self, kind: str) -> list[str]:
        return sorted(name for (k, name) in self.specs() if k == kind)

    def spec(self, kind: str, name: str) -> PluginSpec:
        if kind not in KINDS:
            raise SelrosError(f"unknown plugin kind {kind!r}; valid kinds: {', '.join(KINDS)}")
        try:
            return self.specs()[(kind, name)]
        except KeyError:
            known = ", ".join(self.names(kind)) or "none installed"
            hint = "".join(f"; note: {b.entry_point} from {b.distribution} failed to load ({b.error})"
                           for b in self.broken)
            raise SelrosError(f"unknown {kind} plugin {name!r}; known {kind} plugins: {known}{hint}") from None

    def load_class(self, kind: str, name: str) -> type[Plugin]:
        """Import and return the class behind a plugin name."""
        spec = self.spec(kind, name)
        obj: Any = self._classes.get((kind, name))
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
        if not (isinstance(obj, type) and issubclass(obj, KINDS[kind])):
            raise SelrosError(f"{kind} plugin {name!r} ({spec.target}) is not a {KINDS[kind].__name__} class")
        self._classes[(kind, name)] = obj
        return obj

    def create(self, kind: str, name: str, params: dict[str, Any] | None = None, where: str = "") -> Plugin:
        """Build a plugin instance from its name and recipe parameters."""
        cls = self.load_class(kind, name)
        try:
            validated: BaseModel = cls.Params.model_validate(params or {})
        except ValidationError as error:
            raise SelrosError(describe_validation_error(error, prefix=where or f"{kind}.params",
                                                        model=cls.Params)) from None
        return cls(validated)


def describe_validation_error(error: ValidationError, prefix: str = "", model: type[BaseModel] | None = None) -> str:
    """One clause per problem, naming the dotted path of the bad field and what is valid."""
    problems = []
    for item in error.errors():
        path = ".".join(str(part) for part in (prefix, *item["loc"]) if part != "")
        message = item["msg"]
        parent = _model_at(model, item["loc"][:-1]) if model is not None else None
        if item["type"] == "extra_forbidden" and parent is not None:
            message = f"unknown key; valid keys: {', '.join(parent.model_fields)}"
        problems.append(f"{path}: {message}")
    return "; ".join(problems)


def _model_at(model: type[BaseModel], loc: tuple) -> type[BaseModel] | None:
    """The nested pydantic model reached by following field names ``loc`` from ``model``."""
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
