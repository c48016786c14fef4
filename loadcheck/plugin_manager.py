"""The plugin manager: loads plugins from the ``loadcheck`` entry-point group.

Built-in and third-party plugins come through the same group. The host calls each
plugin's registration hooks itself, with a ``register`` callback bound to that plugin,
so that it knows which plugin registered which method or reader (pluggy does not
record this, and the report must). A plugin that fails to import or to register is
reported and skipped, unless strict mode is on (``--strict-plugins`` or the environment
variable ``LOADCHECK_STRICT_PLUGINS=1``). Two plugins that register the same id are an
error naming both.
"""

from __future__ import annotations

import os
import traceback
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from importlib.metadata import EntryPoint, entry_points
from typing import Any

import pluggy

from loadcheck import hookspecs
from loadcheck.descriptors import MethodDescriptor, ReaderDescriptor
from loadcheck.errors import PluginError
from loadcheck.results import PluginInfo
from loadcheck.standards_data import load_editions

STRICT_ENV = "LOADCHECK_STRICT_PLUGINS"


@dataclass(frozen=True)
class PluginOrigin:
    """Which plugin registered something, and from which distribution."""

    name: str
    distribution: str | None
    version: str | None

    def __str__(self) -> str:
        if self.distribution:
            return f"{self.name!r} (from {self.distribution} {self.version or '?'})"
        return repr(self.name)


@dataclass(frozen=True)
class RegisteredMethod:
    descriptor: MethodDescriptor
    origin: PluginOrigin


@dataclass(frozen=True)
class RegisteredReader:
    descriptor: ReaderDescriptor
    origin: PluginOrigin


@dataclass
class PluginRegistry:
    """The loaded plugins, what each registered, and what failed."""

    manager: pluggy.PluginManager
    methods: dict[str, RegisteredMethod] = field(default_factory=dict)
    readers: dict[str, RegisteredReader] = field(default_factory=dict)
    plugins: dict[str, PluginOrigin] = field(default_factory=dict)
    errors: list[str] = field(default_factory=list)

    def plugin_infos(self) -> list[PluginInfo]:
        """Every loaded plugin with its distribution version and registrations."""
        infos = []
        for name, origin in self.plugins.items():
            infos.append(
                PluginInfo(
                    name=name,
                    distribution=origin.distribution,
                    version=origin.version,
                    methods=[m for m, r in self.methods.items() if r.origin.name == name],
                    readers=[m for m, r in self.readers.items() if r.origin.name == name],
                )
            )
        return infos


def strict_from_environment() -> bool:
    """Whether ``LOADCHECK_STRICT_PLUGINS`` asks for strict plugin loading."""
    return os.environ.get(STRICT_ENV, "").strip().lower() in {"1", "true", "yes", "on"}


def new_manager() -> pluggy.PluginManager:
    """A pluggy manager that knows loadcheck's hook specifications."""
    manager = pluggy.PluginManager(hookspecs.PROJECT_NAME)
    manager.add_hookspecs(hookspecs)
    return manager


def load_plugins(
    *,
    strict: bool | None = None,
    entry_point_list: Iterable[EntryPoint] | None = None,
    extra_plugins: Iterable[tuple[str, object]] = (),
) -> PluginRegistry:
    """Load every plugin of the entry-point group and collect its registrations.

    :param strict: make any plugin failure fatal; ``None`` reads the environment.
    :param entry_point_list: the entry points to load (default: the installed ones).
    :param extra_plugins: ``(name, plugin object)`` pairs registered in addition,
        for tests and embedding.
    :raises PluginError: on a duplicate id, or on any plugin failure in strict mode.
    """
    if strict is None:
        strict = strict_from_environment()
    registry = PluginRegistry(manager=new_manager())
    load_editions().start_claims()
    if entry_point_list is None:
        entry_point_list = entry_points(group=hookspecs.PROJECT_NAME)
    candidates: list[tuple[PluginOrigin, Callable[[], object]]] = []
    for ep in sorted(entry_point_list, key=lambda e: e.name):
        dist = getattr(ep, "dist", None)
        origin = PluginOrigin(
            ep.name,
            dist.name if dist is not None else None,
            dist.version if dist is not None else None,
        )
        candidates.append((origin, ep.load))
    for name, plugin in extra_plugins:
        candidates.append((PluginOrigin(name, None, None), lambda plugin=plugin: plugin))

    for origin, load in candidates:
        if origin.name in registry.plugins:
            _fail(registry, strict, f"plugin {origin} skipped: the name is already taken by "
                  f"{registry.plugins[origin.name]}")
            continue
        try:
            plugin = load()
            registry.manager.register(plugin, name=origin.name)
        except Exception as exc:  # a broken plugin must not take the others down
            _fail(registry, strict, f"plugin {origin} failed to load: {_cause(exc)}")
            continue
        try:
            methods, readers = _collect(registry.manager, plugin)
        except Exception as exc:
            registry.manager.unregister(plugin)
            _fail(registry, strict, f"plugin {origin} failed to register: {_cause(exc)}")
            continue
        _add(registry.methods, methods, origin, "method", RegisteredMethod)
        _add(registry.readers, readers, origin, "reader", RegisteredReader)
        registry.plugins[origin.name] = origin
    _check_standards_data(registry, strict)
    return registry


def _check_standards_data(registry: PluginRegistry, strict: bool) -> None:
    """Report edition files that could not be read or that no plugin computes."""
    editions = load_editions()
    for message in [*editions.errors, *editions.kind_errors]:
        _fail(registry, strict, f"standards data: {message}")
    for edition in editions.unclaimed():
        _fail(registry, strict, f"standards data: {edition.path}: kind {edition.data.kind!r} "
              f"is computed by no loaded plugin, so {edition.data.method_id!r} is not available")


def _collect(
    manager: pluggy.PluginManager, plugin: object
) -> tuple[list[MethodDescriptor], list[ReaderDescriptor]]:
    """Call the plugin's own registration hooks and return what it registered."""
    methods: list[MethodDescriptor] = []
    readers: list[ReaderDescriptor] = []

    def register_method(descriptor: MethodDescriptor) -> None:
        if not isinstance(descriptor, MethodDescriptor):
            raise TypeError(f"register() expects a MethodDescriptor, got {descriptor!r}")
        methods.append(descriptor)

    def register_reader(descriptor: ReaderDescriptor) -> None:
        if not isinstance(descriptor, ReaderDescriptor):
            raise TypeError(f"register() expects a ReaderDescriptor, got {descriptor!r}")
        readers.append(descriptor)

    hooks: dict[str, Callable[..., Any]] = {
        "loadcheck_register_methods": register_method,
        "loadcheck_register_readers": register_reader,
    }
    for hook_name, callback in hooks.items():
        caller = getattr(manager.hook, hook_name)
        for impl in caller.get_hookimpls():
            if impl.plugin is plugin:
                impl.function(**{arg: callback for arg in impl.argnames})
    return methods, readers


def _add(
    table: dict[str, Any],
    descriptors: list[Any],
    origin: PluginOrigin,
    what: str,
    wrap: Callable[..., Any],
) -> None:
    for descriptor in descriptors:
        previous = table.get(descriptor.id)
        if previous is not None:
            raise PluginError(
                f"{what} id {descriptor.id!r} is registered by two plugins: "
                f"{previous.origin} and {origin}; uninstall or disable one of them"
            )
        table[descriptor.id] = wrap(descriptor, origin)


def _cause(exc: BaseException) -> str:
    frames = traceback.extract_tb(exc.__traceback__)
    where = f" (at {frames[-1].filename}:{frames[-1].lineno})" if frames else ""
    return f"{type(exc).__name__}: {exc}{where}"


def _fail(registry: PluginRegistry, strict: bool, message: str) -> None:
    if strict:
        raise PluginError(message + " [strict plugin loading]")
    registry.errors.append(message)
