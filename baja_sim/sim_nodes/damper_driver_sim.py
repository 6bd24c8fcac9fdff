"""damper_driver_sim: the car's damper_driver node with a simulated board in the same process.

python-can's ``virtual`` bus connects only buses of one process, so the simulated
current-driver board (:class:`baja_sim.hardware.sim_board.SimBoard`, same DBC) runs here in
a thread on the node's channel; the node itself is the car's, unchanged (the car side
never imports the desk side). The bus is always python-can's ``virtual`` one (in-process,
nothing leaves it), on ``bus.channel``; ``bus.interface`` is not used. The board is made
at configure (its channel is a parameter) and removed at cleanup. A managed node like the
car's: configure and activate it (``baja_control.nodes.lifecycle_manager``)::

    python -m baja_sim.sim_nodes.damper_driver_sim --ros-args --params-file config/can.yaml
"""

from __future__ import annotations

import time

from baja_control.nodes.damper_driver import DamperDriverNode
from baja_control.nodes.params_bridge import run_node
from baja_sim.hardware.sim_board import SimBoard, start_in_process_board


class SimulatedBoardDriverNode(DamperDriverNode):
    """The damper driver node and a simulated board on its virtual CAN channel."""

    bus_interface = "virtual"

    def __init__(self) -> None:
        super().__init__()
        self.board: SimBoard | None = None

    def _configure(self) -> None:
        """The driver's configure, then the board on its channel (the bus it opens)."""
        super()._configure()
        self._board_bus, self.board, self.board_thread = start_in_process_board(
            self.driver.dbc, self.driver.rating, self.params.bus.channel, self.params.command_timeout_s
        )
        self.get_logger().info(f"simulated board on virtual/{self.params.bus.channel} (in-process)")

    def _cleanup(self) -> None:
        super()._cleanup()
        self._close_board()

    def close(self) -> None:
        super().close()
        self._close_board()

    def _close_board(self) -> None:
        if self.board is None:
            return
        time.sleep(0.02)  # the board takes the last (SAFE) frame
        self.board_thread.close()
        self._board_bus.shutdown()
        self.board = None


def main(args: list[str] | None = None) -> int:
    return run_node(SimulatedBoardDriverNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
