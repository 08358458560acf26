# The team link of radio mode (region_tracking/nodes/team_link_node.py; `robot --radio`, or
# `ros2 launch region_tracking robot.launch.py radio:=true`): what one robot's reports may
# cost on its radio and what gives way when the link is full (docs/deployment.md, "Radio
# mode"). Set link_rate to the radio's data rate per robot to have the reports fit in it.
# Keys, order and comments are generated from the parameter declarations (python -m
# region_tracking.tools.param_reference --yaml); values are yours to change.
/**:
  ros__parameters:
    # Also offer /<robot>/team/pose and /<robot>/team/targets on the team domain (published
    #   only while something there subscribes, such as a base station): 2 endpoints more in
    #   every teammate's discovery. (read-only)
    named_topics: true
    # Send /team/reports reliable (keep last 1) instead of best effort: acknowledgements
    #   and repairs cost radio bytes, and a report is replaced by the next anyway. (read-
    #   only)
    reliable: false
    # Most reports a second this robot sends its team. (Hz, range [0.1, 50])
    max_report_rate: 2.0
    # A full link lowers the report rate down to this, then drops targets (farthest first)
    #   instead; keep several reports inside the planners' peer_timeout. (Hz, range [0.05,
    #   50])
    min_report_rate: 1.0
    # This robot's radio data rate; 0: not limited (reports go at max_report_rate with
    #   every target). (bit/s, range [0, 1e+10])
    link_rate: 0.0
    # Share of link_rate reports may take (the rest is left to discovery bursts and other
    #   traffic). (range (0, 1])
    link_share: 0.5
    # Copies of each report the radio carries: 1 by multicast, one per teammate by unicast;
    #   -1: 1, or the teammates heard when the team has static peers (multicast dropped).
    #   (range [1, 10000] or -1)
    report_copies: -1
    # At most this many teammates' reports are passed on to the robot's own graph (more are
    #   dropped, with a warning). (range [1, 10000], read-only)
    max_teammates: 64
    # The team's shared world frame (REP 105 map): goals, team topics, odometry/filtered.
    #   Never prefixed. (read-only)
    map_frame: map
    # The robot's continuous odometry frame (REP 105 odom); prefixed with the namespace
    #   ('robot1/odom') unless it holds a '/'. (read-only)
    odom_frame: odom
    # The robot's body frame (REP 105 base_link); prefixed like odom_frame. (read-only)
    base_frame: base_link
