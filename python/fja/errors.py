# SPDX-License-Identifier: Apache-2.0
"""Exceptions of the fja package: what a node answered, named."""
from __future__ import annotations

from typing import Optional

from .protocol import (AppError, CanError, FaultCause, FAULT_VALUE_UNIT, database,
                       fault_value_text, name_of)

__all__ = ["FjaError", "BusError", "NodeSilent", "NodeError", "JointFault", "ParamError",
           "CalibrationError"]


def function_name(function: int) -> str:
    """The message name of a function code ("SET_MODE"), "none" for 0xFF."""
    if function == 0xFF:
        return "none"
    msg = database.by_function(function)
    return msg.name if msg is not None else f"0x{function:02X}"


class FjaError(Exception):
    """Base of every exception the package raises about a joint or the bus."""


class BusError(FjaError):
    """The CAN interface cannot be opened or used (no such interface, down, no permission)."""


class NodeSilent(FjaError, TimeoutError):
    """The node did not answer in time (no STATUS, PARAM_VALUE or VERSION)."""

    def __init__(self, node: int, what: str, timeout_s: float) -> None:
        super().__init__(f"node {node} is silent: no {what} within {timeout_s * 1e3:.0f} ms")
        self.node = node
        self.what = what
        self.timeout_s = timeout_s


class NodeError(FjaError):
    """The node refused a frame with an ERROR frame (fja_can_proto.h, "Error handling").

    Attributes: ``reason`` (CanError, e.g. REJECTED, or the raw int when
    unknown), ``reason_name``, ``function`` (code of the refused frame) and
    ``function_name`` ("SET_MODE"), ``app_err`` (AppError when the reason is
    REJECTED, e.g. STATE for a mode change while a fault is latched, else
    None) with ``app_err_name``, ``reject_count`` (mod 256), ``host_time_s``.
    """

    def __init__(self, node: int, reason: int, function: int, app_err: int, reject_count: int,
                 host_time_s: float = 0.0) -> None:
        self.node = node
        self.reason_name = name_of(CanError, reason)
        self.reason = CanError(reason) if self.reason_name[0] != "u" else reason
        self.function = function
        self.function_name = function_name(function)
        self.app_err: Optional[int] = None
        self.app_err_name = ""
        if reason == CanError.REJECTED:
            self.app_err_name = name_of(AppError, app_err)
            self.app_err = AppError(app_err) if self.app_err_name[0] != "u" else app_err
        self.reject_count = reject_count
        self.host_time_s = host_time_s
        text = f"node {node} refused {self.function_name}: {self.reason_name}"
        if self.app_err is not None:
            text += f" ({self.app_err_name})"
        super().__init__(text)


class JointFault(FjaError):
    """A FAULT frame: the joint latched a cause (zero current until CLEAR_FAULT).

    Attributes: ``cause`` (FaultCause, e.g. WATCHDOG, or the raw int),
    ``cause_name``, ``tick`` (the joint's tick counter, low 24 bits),
    ``value`` (the figure that tripped it) and ``value_unit``, ``host_time_s``.
    """

    def __init__(self, node: int, code: int, tick: int, value: float,
                 host_time_s: float = 0.0) -> None:
        self.node = node
        self.cause_name = name_of(FaultCause, code)
        self.cause = FaultCause(code) if self.cause_name[0] != "u" else code
        self.tick = tick
        self.value = value
        self.value_unit = FAULT_VALUE_UNIT.get(self.cause, "") if isinstance(
            self.cause, FaultCause) else ""
        self.host_time_s = host_time_s
        self.value_text = fault_value_text(code, value)  # "EMCY 0x2310, ..." or ""
        shown = self.value_text or (
            f"value {value:.6g}{' ' + self.value_unit if self.value_unit else ''}")
        super().__init__(f"node {node} latched fault {self.cause_name} at tick {tick} "
                         f"({shown})")


class ParamError(FjaError):
    """A PARAM_VALUE answer with a non-zero result (e.g. a save that failed)."""

    def __init__(self, node: int, what: str, result: int) -> None:
        self.node = node
        self.result = result
        self.result_name = name_of(AppError, result)
        super().__init__(f"node {node}: {what} failed: {self.result_name} ({result})")


class CalibrationError(FjaError):
    """A joint-encoder calibration that did not end DONE (the state says why)."""

    def __init__(self, node: int, state: int) -> None:
        from .protocol import CalState
        self.node = node
        self.state = state
        self.state_name = name_of(CalState, state)
        super().__init__(f"node {node}: calibration ended {self.state_name}")
