"""Hook specifications: everything a loadcheck plugin can implement.

A plugin is a module (or object) registered through the entry-point group
``loadcheck`` of its distribution::

    [project.entry-points.loadcheck]
    my_plugin = "my_package.my_plugin"

and implements one or more of the hooks below, each decorated with
``loadcheck.hookimpl``. The built-in plugins in ``loadcheck.plugins`` are registered
the same way and are the examples to copy.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import pluggy

if TYPE_CHECKING:
    from loadcheck.descriptors import MethodDescriptor, ReaderDescriptor
    from loadcheck.results import Figure, LoadSummary

PROJECT_NAME = "loadcheck"
"""The pluggy project name and the entry-point group."""

hookspec = pluggy.HookspecMarker(PROJECT_NAME)
hookimpl = pluggy.HookimplMarker(PROJECT_NAME)


@hookspec
def loadcheck_register_methods(register: Callable[[MethodDescriptor], None]) -> None:
    """Register the load-case methods this plugin provides.

    Called once per plugin, when the plugin manager loads the plugins, before any
    input is read. Call ``register`` once for each `MethodDescriptor`. Method ids must
    be unique over all plugins: a second registration of the same id is an error that
    names both plugins. If this hook raises, the plugin is reported and skipped (fatal
    in strict mode); what it registered before raising is discarded.

    :param register: callback taking one `loadcheck.descriptors.MethodDescriptor`.
    :return: nothing; the return value is ignored (not ``firstresult``).
    """


@hookspec
def loadcheck_register_readers(register: Callable[[ReaderDescriptor], None]) -> None:
    """Register the input readers this plugin provides.

    Called once per plugin, when the plugin manager loads the plugins. Call
    ``register`` once for each `ReaderDescriptor`. Reader ids must be unique over all
    plugins (a duplicate is an error naming both plugins). Failures are handled as for
    `loadcheck_register_methods`.

    :param register: callback taking one `loadcheck.descriptors.ReaderDescriptor`.
    :return: nothing; the return value is ignored (not ``firstresult``).
    """


@hookspec
def loadcheck_report_figures(method_id: str, summary: LoadSummary) -> list[Figure] | None:
    """Figures for the report section of one method (e.g. the worst case's time history).

    Called while the PDF report is written, once for each method in ``summary.methods``,
    on every plugin. A plugin answers only for the method ids it registered and returns
    None for the others. Every plugin's answer is collected (not ``firstresult``); the
    report draws each `loadcheck.results.Figure` as a vector plot in the method's section,
    after the tables it renders from the results themselves. A figure is data, so a
    plugin needs no PDF library.

    :param method_id: the id of the method whose section is being written.
    :param summary: the whole `LoadSummary` of the run.
    :return: a list of figures, or None.
    """
