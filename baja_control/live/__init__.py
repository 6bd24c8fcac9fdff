"""The live view for the pit: the graph's topics as Foxglove WebSocket channels (pure parts, no rclpy).

:mod:`.channels` maps the recorded topics to channel descriptions (ROS 2 ``.msg`` schemas,
CDR messages forwarded as received), :mod:`.throttle` caps each channel's rate,
:mod:`.host` checks the address the server listens on, :mod:`.params` holds the node's
parameters. The ROS adapter is :mod:`baja_control.nodes.live_view`.
"""
