"""example-robot-data's robots by the names its own loader gives them.

The installed package has no Python module: its files live under the install prefix
(``share/example-robot-data/robots``). Each entry gives the file and whether
example-robot-data's loader gives the robot a free-flyer root.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

__all__ = ["ROBOTS", "Robot"]


@dataclass(frozen=True)
class Robot:
    """A robot of example-robot-data.

    Attributes:
        name: Name used by ``example_robot_data.load``.
        path: File relative to the robots directory.
        floating: Whether the loader adds a free-flyer root joint.
    """

    name: str
    path: str
    floating: bool = False

    def file(self, robots: Path) -> Path:
        """Absolute path of the description under ``robots``."""
        return robots / self.path


def _r(name: str, path: str, floating: bool = False) -> Robot:
    return Robot(name, path, floating)


#: Every robot of example-robot-data 6.0, keyed by name. The names are the loader's;
#: ``cassie_*``, ``iris_full``, ``romeo_*`` and ``talos_reduced_corrected`` name the
#: package's other files of the same robots. ``ur3`` is ``ur3_robot.urdf`` (the
#: loader maps it to UR5's class); ``ur_description/urdf/ur3.urdf`` is an empty
#: xacro leftover with no link and is not a robot.
ROBOTS: dict[str, Robot] = {r.name: r for r in (
    _r("a1", "a1_description/urdf/a1.urdf", True),
    _r("alex_nub_hands", "alex_description/urdf/alex_nub_hands.urdf"),
    _r("alex_psyonic_hands", "alex_description/urdf/alex_psyonic_hands.urdf"),
    _r("alex_sake_hands", "alex_description/urdf/alex_sake_hands.urdf"),
    _r("alexander", "alexander_description/urdf/alexander_v1.lowerBodyOnly.urdf", True),
    _r("allegro_left_hand", "allegro_hand_description/urdf/allegro_left_hand.urdf"),
    _r("allegro_right_hand", "allegro_hand_description/urdf/allegro_right_hand.urdf"),
    _r("anymal", "anymal_b_simple_description/robots/anymal.urdf", True),
    _r("anymal_c", "anymal_c_simple_description/urdf/anymal.urdf", True),
    _r("anymal_kinova", "anymal_b_simple_description/robots/anymal-kinova.urdf", True),
    _r("asr_twodof", "asr_twodof_description/urdf/TwoDofs.urdf"),
    _r("b1", "b1_description/urdf/b1.urdf", True),
    _r("b1_z1", "b1_description/urdf/b1-z1.urdf", True),
    _r("baxter", "baxter_description/urdf/baxter.urdf"),
    _r("bolt", "bolt_description/robots/bolt.urdf", True),
    _r("borinot", "borinot_description/urdf/borinot_flying_arm_2.urdf", True),
    _r("cassie", "cassie_description/robots/cassie.sdf", True),
    _r("cassie_reduced", "cassie_description/robots/cassie_reduced.sdf"),  # pinned to the world by the file
    _r("cassie_simple", "cassie_description/robots/cassie_simple.sdf"),
    _r("cassie_v2", "cassie_description/robots/cassie_v2.sdf", True),
    _r("cassie_wo_gearbox_spring", "cassie_description/robots/cassie_wo_gearbox_spring.sdf"),
    _r("centauro", "centauro_description/urdf/centauro.urdf", True),
    _r("double_pendulum", "double_pendulum_description/urdf/double_pendulum.urdf"),
    _r("double_pendulum_continuous", "double_pendulum_description/urdf/double_pendulum_continuous.urdf"),
    _r("double_pendulum_simple", "double_pendulum_description/urdf/double_pendulum_simple.urdf"),
    _r("finger_edu", "finger_edu_description/robots/finger_edu.urdf"),
    _r("g1", "g1_description/urdf/g1_29dof_rev_1_0.urdf", True),
    _r("g1_with_hands", "g1_description/urdf/g1_29dof_with_hand_rev_1_0.urdf", True),
    _r("go1", "go1_description/urdf/go1.urdf", True),
    _r("go2", "go2_description/urdf/go2.urdf", True),
    _r("hector", "hector_description/robots/quadrotor_base.urdf", True),
    _r("hextilt", "hextilt_description/urdf/hextilt_flying_arm_5.urdf", True),
    _r("human", "human_description/robots/human.urdf", True),
    _r("hyq", "hyq_description/robots/hyq_no_sensors.urdf", True),
    _r("icub", "icub_description/robots/icub.urdf", True),
    _r("icub_reduced", "icub_description/robots/icub_reduced.urdf", True),
    _r("iris", "iris_description/robots/iris_simple.urdf", True),
    _r("iris_full", "iris_description/robots/iris.urdf", True),
    _r("kinova", "kinova_description/robots/kinova.urdf"),
    _r("laikago", "laikago_description/urdf/laikago.urdf", True),
    _r("panda", "panda_description/urdf/panda.urdf"),
    _r("panda_collision", "panda_description/urdf/panda_collision.urdf"),
    _r("pr2", "pr2_description/urdf/pr2.urdf"),
    _r("quadruped", "quadruped_description/urdf/quadruped.urdf", True),
    _r("romeo", "romeo_description/urdf/romeo.urdf", True),
    _r("romeo_small", "romeo_description/urdf/romeo_small.urdf", True),
    _r("romeo_laas_small", "romeo_description/urdf/romeo_laas_small.urdf", True),
    _r("simple_humanoid", "simple_humanoid_description/urdf/simple_humanoid.urdf", True),
    _r("simple_humanoid_classical", "simple_humanoid_description/urdf/simple_humanoid_classical.urdf", True),
    _r("so100", "so_arm_description/urdf/so100.urdf"),
    _r("so101", "so_arm_description/urdf/so101.urdf"),
    _r("solo8", "solo_description/robots/solo.urdf", True),
    _r("solo12", "solo_description/robots/solo12.urdf", True),
    _r("talos", "talos_data/robots/talos_reduced.urdf", True),
    _r("talos_arm", "talos_data/robots/talos_left_arm.urdf"),
    _r("talos_box", "talos_data/robots/talos_reduced_box.urdf", True),
    _r("talos_full", "talos_data/robots/talos_full_v2.urdf", True),
    _r("talos_full_box", "talos_data/robots/talos_full_v2_box.urdf", True),
    _r("talos_reduced_corrected", "talos_data/robots/talos_reduced_corrected.urdf", True),
    _r("tiago", "tiago_description/robots/tiago.urdf"),
    _r("tiago_dual", "tiago_description/robots/tiago_dual.urdf"),
    _r("tiago_no_hand", "tiago_description/robots/tiago_no_hand.urdf"),
    _r("tiago_pro", "tiago_pro_description/robots/tiago_pro.urdf"),
    _r("ur3", "ur_description/urdf/ur3_robot.urdf"),
    _r("ur3_gripper", "ur_description/urdf/ur3_gripper.urdf"),
    _r("ur3_limited", "ur_description/urdf/ur3_joint_limited_robot.urdf"),
    _r("ur5", "ur_description/urdf/ur5_robot.urdf"),
    _r("ur5_gripper", "ur_description/urdf/ur5_gripper.urdf"),
    _r("ur5_limited", "ur_description/urdf/ur5_joint_limited_robot.urdf"),
    _r("ur10", "ur_description/urdf/ur10_robot.urdf"),
    _r("ur10_limited", "ur_description/urdf/ur10_joint_limited_robot.urdf"),
    _r("xarm7", "xarm_description/urdf/xarm7.urdf"),
    _r("z1", "z1_description/urdf/z1.urdf"),
)}
