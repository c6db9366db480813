# SPDX-License-Identifier: Apache-2.0
"""fja: the host library of the flexible joint actuator, over python-can.

    import fja
    with fja.Bus("can0") as bus:
        print(bus.scan())
        with bus.joint(1) as j:          # disabled on leaving the block, error or not
            j.set_mode("zero_torque")     # the heartbeat thread now holds the mode
            for st in j.stream(duration_s=5.0):
                print(st.host_time_s, st.tau_a_nm)

Frame layouts come from docs/fja.dbc and parameter names from
firmware/app/fja_params_table.h, both read at import from the clone this
package sits in (docs/python.md).  The joint's angle, velocity and current
are not on the bus yet: State carries them as None until the STATE frame
exists.
"""
from .bus import Bus, FaultEvent, Joint, NodeInfo, Params, State
from .capture import COLUMNS, Recorder, read_csv
from .dbc import DecodeError, EncodeError
from .errors import (BusError, CalibrationError, FjaError, JointFault, NodeError, NodeSilent,
                     ParamError)
from .ident import CalResult, IdentLog, cal_duration_s, fit
from .params import ParamFileError
from .protocol import (AppError, CalState, CanError, FaultBit, FaultCause, IdentKind, Mode,
                       StatusBit, Structure)

__version__ = "0.1.0"

__all__ = [
    "Bus", "Joint", "State", "NodeInfo", "FaultEvent", "Params", "Recorder", "COLUMNS",
    "read_csv", "EncodeError", "DecodeError", "FjaError", "BusError", "NodeSilent", "NodeError",
    "JointFault", "ParamError", "CalibrationError", "ParamFileError", "IdentLog", "CalResult",
    "cal_duration_s", "fit", "Mode", "Structure", "IdentKind", "FaultCause", "CanError",
    "AppError", "CalState", "StatusBit", "FaultBit",
]
