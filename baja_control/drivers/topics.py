"""Topics of the hardware drivers (relative names, as in :mod:`baja_control.graph.topics`).

Kept beside the drivers until they join the graph's bring-up (then they belong in
``graph.topics.ALL_TOPICS``, so the recorder takes them).
"""

from __future__ import annotations

from baja_control.graph.topics import Topic

DAMPER_FEEDBACK = Topic("damper/feedback", "baja_msgs/msg/DamperFeedback", "state",
                        "the current-driver board's feedback over CAN: measured currents, coils, faults, driver state")
