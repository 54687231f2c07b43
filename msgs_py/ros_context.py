"""``with ros_context(args): ...`` for node ``main`` functions (imports rclpy; nodes only).

rclpy 7.1.6 (the Jazzy wheel pinned here) returns ``None`` from ``rclpy.init``, so the
``with rclpy.init(args=args):`` pattern of newer rclpy fails with "'NoneType' object does not support
the context manager protocol". This is the drop-in: init, yield, and always shut down; Ctrl-C
(``KeyboardInterrupt``) and an external shutdown (``ExternalShutdownException``, what rclpy's SIGINT
handler causes inside ``spin``) end the block quietly.
"""
from __future__ import annotations

from contextlib import contextmanager
from typing import Iterator


@contextmanager
def ros_context(args=None) -> Iterator[None]:
    import rclpy
    from rclpy.executors import ExternalShutdownException

    rclpy.init(args=args)
    try:
        yield
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        # Ctrl-C can land in a finalizer (e.g. a Future's __del__), where Python ignores the KeyboardInterrupt;
        # rclpy's SIGINT handler has shut the context down all the same, so spin then fails with "context is
        # not valid". After a shutdown that is the shutdown, not an error; before one, it is.
        if rclpy.ok():
            raise
    finally:
        rclpy.try_shutdown()


def spin_node(make_node, args=None) -> int:
    """Create a node inside ``ros_context`` and spin it until Ctrl-C / shutdown; returns the exit code.

    A callback raising ``SystemExit(code)`` ends the node with that code (used by tests)."""
    import rclpy

    with ros_context(args):
        node = make_node()
        try:
            rclpy.spin(node)
        except SystemExit as exc:
            return int(exc.code or 0)
        finally:
            node.destroy_node()
    return 0
