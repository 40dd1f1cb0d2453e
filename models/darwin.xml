<!--
  darwin.xml - a DARwIn-OP-class humanoid for gaitlab, written for this project from
  public specifications (no CAD, no meshes, no third-party model files copied).

  SOURCES (S) and ESTIMATES (E)
  S1 ROBOTIS e-Manual, DARwIn-OP specification: height 0.455 m (454.5 mm), weight 2.8 kg,
     20 DoF (6 per leg, 3 per arm, 2 in the neck), Dynamixel MX-28 actuators.
  S2 DARwIn-OP Framework kinematics constants (Kinematics.h): LEG_SIDE_OFFSET 37.0 mm
     (hip width 74 mm), THIGH_LENGTH 93.0 mm, CALF_LENGTH 93.0 mm, ANKLE_LENGTH 33.5 mm
     (ankle axis to sole), LEG_LENGTH 219.5 mm.
  S3 DARwIn-OP foot plate 104 x 66 mm (ROBOTIS dimension drawings).
  S4 The thesis's Table A.4 (Dynamixel MX-28 in simulation): max torque 2.5 N m,
     max speed 12.26 rad/s, damping 0.002, static friction 0.025 N m.
  S5 gaitlab notes (shared/notes/walking-facts.md): a prototype of this robot class stood
     well with kp 20, kv 0.3, damping 0.1, frictionloss 0.01, armature 0.005.
  S6 Webots (the thesis's simulator) resolves contacts with ODE's Coulomb friction: a foot
     below its friction limit does not slide. MuJoCo's friction is soft; its `impratio`
     (ratio of frictional to normal constraint impedance, default 1) stiffens it, and
     MuJoCo Menagerie's legged robots set it for that reason (mujoco_menagerie issue #45:
     "important to allow soft foot contact but limit slipping").
  E  Everything else is estimated: torso/head/arm box and capsule sizes, hip-yaw-to-hip-roll
     offset 32.2 mm, hips 122.2 mm below the torso origin, shoulder offset 82 mm, upper arm
     60 mm, forearm 129 mm, neck/head offsets (chosen so that the straight-legged height is
     exactly 0.455 m, S1), and the mass split (MX-28 = 72 g each; brackets guessed; the
     torso takes the remainder so the total is 2.8 kg, S1).

  JOINT CONVENTION OF THIS MODEL (the controller's convention is mapped onto it by
  darwin.joints.toml): x forward, y left, z up; zero pose = legs straight, arms hanging.
  All pitch axes are +y, all roll axes +x, all yaw axes +z, on both sides (not mirrored):
    hip/knee/ankle pitch: negative hip pitch = thigh forward; positive knee = bent;
      feet flat when hip_pitch + knee + ankle_pitch = 0 (e.g. -0.4, 0.8, -0.4).
    hip/ankle roll: positive = foot moves to +y (left); feet flat when hip_roll + ankle_roll = 0.
    hip yaw: positive = toes turn left.  shoulder pitch: negative = arm forward.
    shoulder roll: positive = arm to +y.  elbow: negative = bent (forearm forward).
    head pan: positive = look left.  head tilt: positive = look down.

  ACTUATORS: one position servo per joint (named like the joint), kp 20 N m/rad, kv 0.3
  N m s/rad, force +-2.5 N m (MX-28 stall torque, S4), ctrlrange = joint range.
  The MX-28 speed limit (12.26 rad/s, S4) is NOT enforced: MuJoCo position actuators do not
  cap speed; the kv velocity damping (plus joint damping) keeps joint speeds moderate.
  JOINTS: armature 0.005, damping 0.1, frictionloss 0.01 (S5: the prototype's values, which
  were measured to stand still for 20 s). The thesis's own Webots values (damping 0.002,
  static friction 0.025 N m, S4) model a different engine's motor; 0.002 would be negligible
  next to kv, so the prototype's measured-good values are used instead.

  FRICTION: impratio 10 (S6). Measured 2026-12-16 with gaitlab (all amplitudes 0, the robot
  standing still on a 6-degree slope, friction 1, i.e. at a tenth of its friction limit): its
  torso crept 29.3 mm downhill in 18 s at impratio 1, 4.1 mm at 10, 1.9 mm at 30, 0.9 mm at
  100; elliptic cones with impratio 10: 1.5 mm but the default walk fell on flat ground.
  10 keeps the default walk (0.162 m/s on flat, 0.159 at impratio 1) for 10% more time per
  trial (30: 25%).

  COLLISIONS: robot geoms have contype 1 / conaffinity 0, the floor 1 / 1, so robot parts
  collide with the floor only, never with each other. Feet touch the floor with four 4-mm
  corner spheres each; the sole boxes are visual (they carry the foot mass). Torso, thighs,
  shins, arms and head have coarse collision shapes so a fallen robot lies on the floor.
-->
<mujoco model="darwin">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast" impratio="10"/>
  <size memory="2M"/>

  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
  </visual>

  <asset>
    <material name="floor" rgba="0.35 0.45 0.5 1"/>
    <material name="body" rgba="0.85 0.85 0.88 1"/>
    <material name="servo" rgba="0.15 0.15 0.15 1"/>
    <material name="sole" rgba="0.25 0.25 0.3 1"/>
  </asset>

  <default>
    <joint armature="0.005" damping="0.1" frictionloss="0.01"/>
    <position kp="20" kv="0.3" forcerange="-2.5 2.5" inheritrange="1"/>
    <geom contype="1" conaffinity="0" material="body"/>
    <default class="visual">
      <geom contype="0" conaffinity="0" material="servo"/>
    </default>
    <default class="corner">
      <geom type="sphere" size="0.004" mass="0" material="sole"/>
      <site type="sphere" size="0.006" rgba="1 0.3 0.3 0.3"/>
    </default>
  </default>

  <worldbody>
    <light name="sun" pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.05" material="floor" contype="1" conaffinity="1"
          priority="1" friction="1.0 0.005 0.0001"/>

    <!-- torso origin = shoulder height; sole bottom is 0.3417 m below it (legs straight) -->
    <body name="torso" pos="0 0 0.3417">
      <freejoint name="root"/>
      <geom name="torso" type="box" pos="0 0 -0.03" size="0.045 0.06 0.058" mass="0.856"/>
      <site name="imu" pos="0 0 0" size="0.005"/>

      <!-- ================= left leg ================= -->
      <body name="l_hip_yaw_link" pos="0 0.037 -0.09">
        <joint name="l_hip_yaw" axis="0 0 1" range="-1.0 1.0"/>
        <geom class="visual" type="cylinder" pos="0 0 -0.012" size="0.012 0.008" mass="0.027"/>
        <body name="l_hip_roll_link" pos="0 0 -0.0322">
          <joint name="l_hip_roll" axis="1 0 0" range="-0.8 0.8"/>
          <geom class="visual" type="box" size="0.024 0.018 0.018" mass="0.167"/>
          <body name="l_thigh" pos="0 0 0">
            <joint name="l_hip_pitch" axis="0 1 0" range="-1.745 1.745"/>
            <geom name="l_thigh" type="capsule" fromto="0 0 -0.018 0 0 -0.075" size="0.019" mass="0.119"/>
            <body name="l_shin" pos="0 0 -0.093">
              <joint name="l_knee" axis="0 1 0" range="0 2.269"/>
              <geom name="l_shin" type="capsule" fromto="0 0 -0.016 0 0 -0.077" size="0.018" mass="0.070"/>
              <body name="l_ankle" pos="0 0 -0.093">
                <joint name="l_ank_pitch" axis="0 1 0" range="-1.4 1.4"/>
                <geom class="visual" type="box" pos="0 0 0.002" size="0.022 0.018 0.018" mass="0.167"/>
                <body name="l_foot" pos="0 0 0">
                  <joint name="l_ank_roll" axis="1 0 0" range="-0.8 0.8"/>
                  <geom name="l_sole" class="visual" type="box" pos="0 0 -0.0295" size="0.052 0.033 0.004"
                        material="sole" mass="0.079"/>
                  <geom name="l_sole_fl" class="corner" pos=" 0.048  0.029 -0.0295"/>
                  <geom name="l_sole_fr" class="corner" pos=" 0.048 -0.029 -0.0295"/>
                  <geom name="l_sole_bl" class="corner" pos="-0.048  0.029 -0.0295"/>
                  <geom name="l_sole_br" class="corner" pos="-0.048 -0.029 -0.0295"/>
                  <site name="l_sole_fl" class="corner" pos=" 0.048  0.029 -0.0295"/>
                  <site name="l_sole_fr" class="corner" pos=" 0.048 -0.029 -0.0295"/>
                  <site name="l_sole_bl" class="corner" pos="-0.048  0.029 -0.0295"/>
                  <site name="l_sole_br" class="corner" pos="-0.048 -0.029 -0.0295"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>

      <!-- ================= right leg ================= -->
      <body name="r_hip_yaw_link" pos="0 -0.037 -0.09">
        <joint name="r_hip_yaw" axis="0 0 1" range="-1.0 1.0"/>
        <geom class="visual" type="cylinder" pos="0 0 -0.012" size="0.012 0.008" mass="0.027"/>
        <body name="r_hip_roll_link" pos="0 0 -0.0322">
          <joint name="r_hip_roll" axis="1 0 0" range="-0.8 0.8"/>
          <geom class="visual" type="box" size="0.024 0.018 0.018" mass="0.167"/>
          <body name="r_thigh" pos="0 0 0">
            <joint name="r_hip_pitch" axis="0 1 0" range="-1.745 1.745"/>
            <geom name="r_thigh" type="capsule" fromto="0 0 -0.018 0 0 -0.075" size="0.019" mass="0.119"/>
            <body name="r_shin" pos="0 0 -0.093">
              <joint name="r_knee" axis="0 1 0" range="0 2.269"/>
              <geom name="r_shin" type="capsule" fromto="0 0 -0.016 0 0 -0.077" size="0.018" mass="0.070"/>
              <body name="r_ankle" pos="0 0 -0.093">
                <joint name="r_ank_pitch" axis="0 1 0" range="-1.4 1.4"/>
                <geom class="visual" type="box" pos="0 0 0.002" size="0.022 0.018 0.018" mass="0.167"/>
                <body name="r_foot" pos="0 0 0">
                  <joint name="r_ank_roll" axis="1 0 0" range="-0.8 0.8"/>
                  <geom name="r_sole" class="visual" type="box" pos="0 0 -0.0295" size="0.052 0.033 0.004"
                        material="sole" mass="0.079"/>
                  <geom name="r_sole_fl" class="corner" pos=" 0.048  0.029 -0.0295"/>
                  <geom name="r_sole_fr" class="corner" pos=" 0.048 -0.029 -0.0295"/>
                  <geom name="r_sole_bl" class="corner" pos="-0.048  0.029 -0.0295"/>
                  <geom name="r_sole_br" class="corner" pos="-0.048 -0.029 -0.0295"/>
                  <site name="r_sole_fl" class="corner" pos=" 0.048  0.029 -0.0295"/>
                  <site name="r_sole_fr" class="corner" pos=" 0.048 -0.029 -0.0295"/>
                  <site name="r_sole_bl" class="corner" pos="-0.048  0.029 -0.0295"/>
                  <site name="r_sole_br" class="corner" pos="-0.048 -0.029 -0.0295"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>

      <!-- ================= left arm ================= -->
      <body name="l_shoulder" pos="0 0.082 0">
        <joint name="l_sho_pitch" axis="0 1 0" range="-3.14 3.14"/>
        <geom class="visual" type="box" pos="0 0.006 0" size="0.014 0.010 0.014" mass="0.026"/>
        <body name="l_upper_arm" pos="0 0.016 0">
          <joint name="l_sho_roll" axis="1 0 0" range="-1.6 1.6"/>
          <geom name="l_upper_arm" type="capsule" fromto="0 0 -0.008 0 0 -0.052" size="0.017" mass="0.168"/>
          <body name="l_forearm" pos="0 0 -0.06">
            <joint name="l_el" axis="0 1 0" range="-2.6 0.3"/>
            <geom name="l_forearm" type="capsule" fromto="0 0 -0.010 0 0 -0.117" size="0.012" mass="0.059"/>
            <site name="l_hand" pos="0 0 -0.129" size="0.005"/>
          </body>
        </body>
      </body>

      <!-- ================= right arm ================= -->
      <body name="r_shoulder" pos="0 -0.082 0">
        <joint name="r_sho_pitch" axis="0 1 0" range="-3.14 3.14"/>
        <geom class="visual" type="box" pos="0 -0.006 0" size="0.014 0.010 0.014" mass="0.026"/>
        <body name="r_upper_arm" pos="0 -0.016 0">
          <joint name="r_sho_roll" axis="1 0 0" range="-1.6 1.6"/>
          <geom name="r_upper_arm" type="capsule" fromto="0 0 -0.008 0 0 -0.052" size="0.017" mass="0.168"/>
          <body name="r_forearm" pos="0 0 -0.06">
            <joint name="r_el" axis="0 1 0" range="-2.6 0.3"/>
            <geom name="r_forearm" type="capsule" fromto="0 0 -0.010 0 0 -0.117" size="0.012" mass="0.059"/>
            <site name="r_hand" pos="0 0 -0.129" size="0.005"/>
          </body>
        </body>
      </body>

      <!-- ================= head ================= -->
      <body name="neck" pos="0 0 0.03">
        <joint name="head_pan" axis="0 0 1" range="-2.0 2.0"/>
        <geom class="visual" type="cylinder" pos="0 0 0.006" size="0.012 0.008" mass="0.025"/>
        <body name="head" pos="0 0 0.015">
          <joint name="head_tilt" axis="0 1 0" range="-0.6 1.0"/>
          <!-- top of head 0.1133 m above the torso origin: 0.3417 + 0.1133 = 0.455 m -->
          <geom name="head" type="box" pos="0.005 0 0.0291" size="0.04 0.045 0.0392" mass="0.155"/>
          <geom class="visual" type="box" pos="0.046 0 0.035" size="0.002 0.03 0.008" rgba="0.1 0.3 0.9 1" mass="0"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="l_hip_yaw" joint="l_hip_yaw"/>
    <position name="l_hip_roll" joint="l_hip_roll"/>
    <position name="l_hip_pitch" joint="l_hip_pitch"/>
    <position name="l_knee" joint="l_knee"/>
    <position name="l_ank_pitch" joint="l_ank_pitch"/>
    <position name="l_ank_roll" joint="l_ank_roll"/>
    <position name="r_hip_yaw" joint="r_hip_yaw"/>
    <position name="r_hip_roll" joint="r_hip_roll"/>
    <position name="r_hip_pitch" joint="r_hip_pitch"/>
    <position name="r_knee" joint="r_knee"/>
    <position name="r_ank_pitch" joint="r_ank_pitch"/>
    <position name="r_ank_roll" joint="r_ank_roll"/>
    <position name="l_sho_pitch" joint="l_sho_pitch"/>
    <position name="l_sho_roll" joint="l_sho_roll"/>
    <position name="l_el" joint="l_el"/>
    <position name="r_sho_pitch" joint="r_sho_pitch"/>
    <position name="r_sho_roll" joint="r_sho_roll"/>
    <position name="r_el" joint="r_el"/>
    <position name="head_pan" joint="head_pan"/>
    <position name="head_tilt" joint="head_tilt"/>
  </actuator>

  <sensor>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_accel" site="imu"/>
    <framequat name="imu_quat" objtype="site" objname="imu"/>
    <touch name="l_touch_fl" site="l_sole_fl"/>
    <touch name="l_touch_fr" site="l_sole_fr"/>
    <touch name="l_touch_bl" site="l_sole_bl"/>
    <touch name="l_touch_br" site="l_sole_br"/>
    <touch name="r_touch_fl" site="r_sole_fl"/>
    <touch name="r_touch_fr" site="r_sole_fr"/>
    <touch name="r_touch_bl" site="r_sole_bl"/>
    <touch name="r_touch_br" site="r_sole_br"/>
  </sensor>

  <!-- "stand": crouch with flat feet (model convention: hip pitch -0.4, knee 0.8, ankle pitch -0.4
       rad), torso at the just-touching height 0.32702 m minus the 0.3 mm resting contact
       penetration; ctrl = the joint angles. qpos order: root (x y z qw qx qy qz), l leg
       (yaw roll pitch knee ank_pitch ank_roll), r leg, l arm (sho_pitch sho_roll el), r arm, head. -->
  <keyframe>
    <key name="stand"
         qpos="0 0 0.3267  1 0 0 0
               0 0 -0.4 0.8 -0.4 0   0 0 -0.4 0.8 -0.4 0
               0 0 0   0 0 0   0 0"
         ctrl="0 0 -0.4 0.8 -0.4 0   0 0 -0.4 0.8 -0.4 0
               0 0 0   0 0 0   0 0"/>
  </keyframe>
</mujoco>
