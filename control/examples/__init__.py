"""Example controllers on the controller contract, shipped with robotarena.

- :class:`ORCA`: optimal reciprocal collision avoidance (RVO2's algorithm, vectorised over
  the robots) toward the path target, its holonomic velocity turned into speed targets;
- :class:`ReactiveAvoidance`: a potential field toward the path target with a keep-right
  vortex around neighbours on a collision course (neighbour sensor), obstacles and walls,
  and a barrier that caps how fast any gap may close;
- :class:`PurePursuit`: pure pursuit along each path segment, lookahead as a parameter;
- :class:`ConstantSpeed`: constant speed targets (the trivial controller of ``bench``);
- :class:`Consensus`: rendezvous, each robot toward the centroid it sees, with the success
  rule :func:`gathered` (``task: {kind: free, success: ...:gathered}``).

:class:`~robotarena.control.gap_follow.GapFollower` (navigation by lidar and odometry alone,
the built-in ``warehouse_lidar``) lives beside the slides' controllers in
``control/gap_follow.py``, the path its scenarios name.

In a scenario: ``control: {mode: custom, controller: "robotarena.control.examples:PurePursuit",
params: {lookahead: 0.2}}``.
"""

from robotarena.control.examples.avoidance import ReactiveAvoidance
from robotarena.control.examples.consensus import Consensus, gathered
from robotarena.control.examples.constant import ConstantSpeed
from robotarena.control.examples.orca import ORCA
from robotarena.control.examples.pursuit import PurePursuit

__all__ = ["ORCA", "Consensus", "ConstantSpeed", "PurePursuit", "ReactiveAvoidance", "gathered"]
