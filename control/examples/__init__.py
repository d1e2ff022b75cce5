"""Example controllers on the controller contract, shipped with robotarena.

- :class:`ORCA`: optimal reciprocal collision avoidance (RVO2's algorithm, vectorised over
  the robots) toward the path target, its holonomic velocity turned into speed targets;
- :class:`ReactiveAvoidance`: a sampled reciprocal-velocity-obstacle law that follows the
  path target and avoids robots (neighbour sensor), obstacles and walls;
- :class:`PurePursuit`: pure pursuit along each path segment, lookahead as a parameter;
- :class:`ConstantSpeed`: constant speed targets (the trivial controller of ``bench``);
- :class:`Consensus`: rendezvous, each robot toward the centroid it sees, with the success
  rule :func:`gathered` (``task: {kind: free, success: ...:gathered}``).

In a scenario: ``control: {mode: custom, controller: "robotarena.control.examples:PurePursuit",
params: {lookahead: 0.2}}``.
"""

from robotarena.control.examples.avoidance import ReactiveAvoidance
from robotarena.control.examples.consensus import Consensus, gathered
from robotarena.control.examples.constant import ConstantSpeed
from robotarena.control.examples.orca import ORCA
from robotarena.control.examples.pursuit import PurePursuit

__all__ = ["ORCA", "Consensus", "ConstantSpeed", "PurePursuit", "ReactiveAvoidance", "gathered"]
