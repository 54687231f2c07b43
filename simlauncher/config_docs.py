"""Typed config dataclasses ↔ ROS parameters and ``--help`` text, without importing rclpy.

Field docs are the attribute docstrings written under each field (the project's convention); they are
read from the source with ``ast`` so one docstring serves the code reader, ``--help`` and the README.
"""
from __future__ import annotations

import ast
import dataclasses
import inspect
import textwrap
import typing
from functools import lru_cache


@lru_cache(maxsize=None)
def field_docs(cls: type) -> dict[str, str]:
    """Attribute docstrings of a dataclass (``{field: doc}``), including inherited ones."""
    docs: dict[str, str] = {}
    for klass in reversed(cls.__mro__):
        if not dataclasses.is_dataclass(klass):
            continue
        try:
            tree = ast.parse(textwrap.dedent(inspect.getsource(klass)))
        except (OSError, TypeError):
            continue
        body = tree.body[0].body
        for node, nxt in zip(body, body[1:] + [None]):
            if isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name) and isinstance(nxt, ast.Expr) \
                    and isinstance(getattr(nxt, "value", None), ast.Constant) and isinstance(nxt.value.value, str):
                docs[node.target.id] = " ".join(nxt.value.value.split())
    return docs


def help_text(cls: type, program: str, summary: str) -> str:
    """``--help`` for a node: its summary and every parameter with type, default and doc."""
    lines = [f"usage: {program} [--ros-args -p name:=value ... | --params-file f.yaml]", ""]
    lines += [summary, "", "parameters:"] if summary else ["parameters:"]
    docs = field_docs(cls)
    hints = typing.get_type_hints(cls)
    for f in dataclasses.fields(cls):
        default = f.default if f.default is not dataclasses.MISSING else (
            f.default_factory() if f.default_factory is not dataclasses.MISSING else "(required)")
        type_name = getattr(hints[f.name], "__name__", str(hints[f.name]))
        lines.append(f"  {f.name} ({type_name}, default {default!r})")
        if f.name in docs:
            lines.append(f"      {docs[f.name]}")
    return "\n".join(lines)


def maybe_print_help(cls: type, program: str, argv, summary: str = "") -> bool:
    """Print ``help_text`` and return True when ``-h``/``--help`` is on the command line."""
    if any(a in ("-h", "--help") for a in list(argv or [])[1:]):
        print(help_text(cls, program, summary))
        return True
    return False


def _numeric_sequence(default) -> bool:
    return isinstance(default, (tuple, list)) and len(default) > 0 and all(
        isinstance(v, (int, float)) and not isinstance(v, bool) for v in default)


def declare_config(node, cls: type, prefix: str = ""):
    """Declare one ROS parameter per field of ``cls`` on ``node`` and build the config from their values.

    Numeric tuples with a default are native ROS arrays (``-p workspace_min:=[0.3,-0.3,0.02]``); other
    lists are comma-separated strings (``-p sim_demos:=a,b``: rclpy cannot type an empty list default).
    """
    hints = typing.get_type_hints(cls)
    docs = field_docs(cls)
    values = {}
    for f in dataclasses.fields(cls):
        default = f.default if f.default is not dataclasses.MISSING else (
            f.default_factory() if f.default_factory is not dataclasses.MISSING else None)
        hint = hints[f.name]
        native_array = _numeric_sequence(default)
        is_list = typing.get_origin(hint) in (list, tuple) and not native_array
        ros_default = list(default) if native_array else (",".join(map(str, default)) if is_list else default)
        if ros_default is None:
            ros_default = ""
        try:
            from rcl_interfaces.msg import ParameterDescriptor  # message class, not rclpy
            descriptor = ParameterDescriptor(description=docs.get(f.name, ""))
            node.declare_parameter(prefix + f.name, ros_default, descriptor)
        except ImportError:  # pragma: no cover - the message package ships with rclpy
            node.declare_parameter(prefix + f.name, ros_default)
        value = node.get_parameter(prefix + f.name).value
        if native_array:
            value = type(default)(type(default[0])(v) for v in value)
        elif is_list:
            value = [v.strip() for v in str(value).split(",") if v.strip()]
            if typing.get_args(hint) and typing.get_args(hint)[0] in (int, float):
                value = [typing.get_args(hint)[0](v) for v in value]
            value = tuple(value) if typing.get_origin(hint) is tuple else value
        elif hint is float and isinstance(value, int):
            value = float(value)
        values[f.name] = value
    return cls(**values)


def add_dataclass_args(parser, cls: type, prefix: str = "", nested: dict | None = None) -> None:
    """One ``--flag`` per field of ``cls`` (help = the field's docstring); fields whose default is an
    instance of a class in ``nested`` get their own flags prefixed ``<field>-``."""
    import argparse

    docs = field_docs(cls)
    for f in dataclasses.fields(cls):
        default = f.default if f.default is not dataclasses.MISSING else f.default_factory()
        if nested and type(default) in nested:
            add_dataclass_args(parser, type(default), f"{prefix}{f.name}_", nested)
            continue
        flag, dest = "--" + (prefix + f.name).replace("_", "-"), prefix + f.name
        # argparse %-formats help strings; a docstring quoting a success rate ("90 %") must not break --help.
        help_ = f"{docs.get(f.name, '')} (default: {default})".replace("%", "%%")
        if isinstance(default, bool):
            parser.add_argument(flag, dest=dest, default=default, action=argparse.BooleanOptionalAction, help=help_)
        elif isinstance(default, tuple):
            kind = type(default[0]) if default else int
            parser.add_argument(flag, dest=dest, default=default, type=kind, nargs="+", help=help_)
        else:
            parser.add_argument(flag, dest=dest, default=default, type=type(default), help=help_)


def dataclass_from_args(cls: type, ns, prefix: str = "", nested: dict | None = None):
    """Build ``cls`` from the namespace filled by ``add_dataclass_args`` (same ``prefix``/``nested``)."""
    kwargs = {}
    for f in dataclasses.fields(cls):
        default = f.default if f.default is not dataclasses.MISSING else f.default_factory()
        if nested and type(default) in nested:
            kwargs[f.name] = dataclass_from_args(type(default), ns, f"{prefix}{f.name}_", nested)
        else:
            value = getattr(ns, prefix + f.name)
            kwargs[f.name] = tuple(value) if isinstance(default, tuple) else value
    return cls(**kwargs)
