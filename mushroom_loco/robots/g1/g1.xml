<!-- Unitree G1 humanoid, 29 DoF (rev 1.0), written for mushroom_loco.
     Sources: link masses, joint ranges, motor classes (peak torque, armature) and the home pose
     are Unitree's published G1 numbers; body offsets and the fixed frame tilts of the hip_roll
     (-0.1749 rad about y, undone at the knee) and shoulder_pitch (±0.27925 rad about x, undone
     at shoulder_roll) links are those of Unitree's public 29-DoF URDF (g1_29dof_rev_1_0). The
     same numbers are named constants in robots/g1/spec.py. Centres of mass and principal
     moments of inertia follow that URDF as well, but each link's principal axes are taken
     aligned with the link frame (the URDF's inertia rotations are dropped): the inertias are
     diagonal approximations, not the published tensors.
     Joints: armature per motor class, frictionloss 0.1 N·m, and passive damping (our
     choice) of 1 N·m·s/rad on the leg and waist motors, 0.5 on the 5020 arm motors and 0.2 on the
     4010 wrists. A fully driven joint then runs free at most at τ_max/damping: 88-139 rad/s on the
     legs, 50 on the 5020s, 25 on the 4010s (rated 20-32, 37, 22 rad/s), so the small motors keep
     their torque; 0.5 on the legs let 120 Hz simulations under random full-torque actions blow up.
     Geometry: primitive shapes (no meshes): box pelvis and torso, capsule head and limbs; each
     sole is two heel-to-toe capsules (r = 0.01, friction 0.6 with priority over the
     floor), flat on the ground in the home pose; the hands are capsules on wrist_yaw.
     Robot geoms collide only with the floor (contype 1 / conaffinity 0 against the floor's
     conaffinity 1); <contact> also excludes, explicitly, the body pairs that touch in the home
     pose, so that switching self-collision on does not make them fight the stand.
     Timestep 0.005 s (200 Hz) with implicitfast: finer than the MAP study's 120 Hz, which is
     also stable (the stiffest PD mode, kp/armature = (2π·10 Hz)², gives ω·dt ≈ 0.3 here), and
     2.5x cheaper than 0.002 s; environments set their own timestep anyway.
     Actuators are torque motors (± the motor's peak torque) in the spec's joint order; the
     position control mode rewrites them into PD actuators (kp, kd from the robot spec). Those
     10 Hz reflected-inertia gains do not balance the robot with constant targets (the ankles are
     too soft for the body's tipping moment; see robots/g1/spec.py): standing needs a feedback. -->
<mujoco model="unitree_g1">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.005" integrator="implicitfast"/>

  <default>
    <default class="g1">
      <joint limited="true" frictionloss="0.1"/>
      <geom contype="1" conaffinity="0" density="0" group="2" rgba="0.7 0.7 0.72 1"/>
      <site group="4" rgba="0.9 0.2 0.2 1"/>
      <default class="m7520_14">
        <joint armature="0.010178" damping="1"/>
      </default>
      <default class="m7520_22">
        <joint armature="0.025102" damping="1"/>
      </default>
      <default class="m5020x2">
        <joint armature="0.007219" damping="1"/>
      </default>
      <default class="m5020">
        <joint armature="0.00361" damping="0.5"/>
      </default>
      <default class="m4010">
        <joint armature="0.00425" damping="0.2"/>
      </default>
      <default class="foot">
        <geom type="capsule" size="0.01" friction="0.6 0.02 0.01" priority="1" rgba="0.15 0.15 0.15 1"/>
      </default>
    </default>
  </default>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.32 0.36 0.40" rgb2="0.22 0.25 0.28"
             width="300" height="300" mark="edge" markrgb="0.5 0.5 0.5"/>
    <material name="grid" texture="grid" texrepeat="1 1" texuniform="true" reflectance="0.1"/>
    <texture name="skybox" type="skybox" builtin="gradient" rgb1="0.45 0.6 0.75" rgb2="0 0 0" width="512"
             height="512"/>
  </asset>

  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <global offwidth="1280" offheight="720"/>
  </visual>

  <worldbody>
    <light name="sun" pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.05" material="grid" contype="0" conaffinity="1"
          friction="0.8 0.02 0.01"/>
    <body name="pelvis" pos="0 0 0.7842" childclass="g1">
      <!-- tracks the centre of mass from 2.6 m away; frames the whole 1.32 m robot -->
      <camera name="track" mode="trackcom" pos="1.3 -2.2 0.05" xyaxes="0.8609 0.5087 0 -0.0495 0.0838 0.9952"/>
      <freejoint name="root"/>
      <inertial pos="0 0 -0.07605" mass="3.813" diaginertia="0.010549 0.0093089 0.0079184"/>
      <geom name="pelvis_collision" type="box" size="0.05 0.07 0.06" pos="0 0 -0.04"/>
      <site name="imu" pos="0 0 0" size="0.01"/>
      <body name="left_hip_pitch_link" pos="0 0.064452 -0.1027">
        <inertial pos="0.002741 0.047791 -0.02606" mass="1.35" diaginertia="0.00181517 0.00153422 0.00116212"/>
        <joint name="left_hip_pitch_joint" class="m7520_14" axis="0 1 0" range="-2.5307 2.8798"/>
        <geom name="left_hip_pitch_collision" type="capsule" size="0.04" fromto="0 0.005 0 0 0.05 -0.03"/>
        <body name="left_hip_roll_link" pos="0 0.052 -0.030465" quat="0.9961787 0 -0.08733858 0">
          <inertial pos="0.029812 -0.001045 -0.087934" mass="1.52" diaginertia="0.00254986 0.00241169 0.00148755"/>
          <joint name="left_hip_roll_joint" class="m7520_22" axis="1 0 0" range="-0.5236 2.9671"/>
          <geom name="left_hip_roll_collision" type="capsule" size="0.045" fromto="0 0 0 0.025 0 -0.1"/>
          <body name="left_hip_yaw_link" pos="0.025001 0 -0.12412">
            <inertial pos="-0.057709 -0.010981 -0.15078" mass="1.702" diaginertia="0.00776166 0.00717575 0.00160139"/>
            <joint name="left_hip_yaw_joint" class="m7520_14" axis="0 0 1" range="-2.7576 2.7576"/>
            <geom name="left_hip_yaw_collision" type="capsule" size="0.055" fromto="0 0 -0.02 -0.07 0.002 -0.16"/>
            <body name="left_knee_link" pos="-0.078273 0.0021489 -0.17734" quat="0.9961787 0 0.08733858 0">
              <inertial pos="0.005457 0.003964 -0.12074" mass="1.932" diaginertia="0.0113804 0.0112778 0.00146458"/>
              <joint name="left_knee_joint" class="m7520_22" axis="0 1 0" range="-0.0873 2.8798"/>
              <geom name="left_knee_collision" type="capsule" size="0.04" fromto="0 0 -0.04 0 0 -0.26"/>
              <body name="left_ankle_pitch_link" pos="0 -9.4445e-05 -0.30001">
                <inertial pos="-0.007269 0 0.011137" mass="0.074" diaginertia="1.89e-05 1.40805e-05 6.9195e-06"/>
                <joint name="left_ankle_pitch_joint" class="m5020x2" axis="0 1 0" range="-0.8727 0.5236"/>
                <body name="left_ankle_roll_link" pos="0 0 -0.017558">
                  <inertial pos="0.026505 0 -0.016425" mass="0.608" diaginertia="0.000217621 0.00167218 0.0016161"/>
                  <joint name="left_ankle_roll_joint" class="m5020x2" axis="1 0 0" range="-0.2618 0.2618"/>
                  <geom name="left_foot" class="foot" fromto="-0.05 0.026 -0.025 0.12 0.026 -0.025"/>
                  <geom name="left_foot_inner" class="foot" fromto="-0.05 -0.026 -0.025 0.12 -0.026 -0.025"/>
                  <site name="left_foot_site" pos="0.035 0 -0.035" size="0.01"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="right_hip_pitch_link" pos="0 -0.064452 -0.1027">
        <inertial pos="0.002741 -0.047791 -0.02606" mass="1.35" diaginertia="0.00181517 0.00153422 0.00116212"/>
        <joint name="right_hip_pitch_joint" class="m7520_14" axis="0 1 0" range="-2.5307 2.8798"/>
        <geom name="right_hip_pitch_collision" type="capsule" size="0.04" fromto="0 -0.005 0 0 -0.05 -0.03"/>
        <body name="right_hip_roll_link" pos="0 -0.052 -0.030465" quat="0.9961787 0 -0.08733858 0">
          <inertial pos="0.029812 0.001045 -0.087934" mass="1.52" diaginertia="0.00254986 0.00241169 0.00148755"/>
          <joint name="right_hip_roll_joint" class="m7520_22" axis="1 0 0" range="-2.9671 0.5236"/>
          <geom name="right_hip_roll_collision" type="capsule" size="0.045" fromto="0 0 0 0.025 0 -0.1"/>
          <body name="right_hip_yaw_link" pos="0.025001 0 -0.12412">
            <inertial pos="-0.057709 0.010981 -0.15078" mass="1.702" diaginertia="0.00776166 0.00717575 0.00160139"/>
            <joint name="right_hip_yaw_joint" class="m7520_14" axis="0 0 1" range="-2.7576 2.7576"/>
            <geom name="right_hip_yaw_collision" type="capsule" size="0.055" fromto="0 0 -0.02 -0.07 -0.002 -0.16"/>
            <body name="right_knee_link" pos="-0.078273 -0.0021489 -0.17734" quat="0.9961787 0 0.08733858 0">
              <inertial pos="0.005457 -0.003964 -0.12074" mass="1.932" diaginertia="0.0113804 0.0112778 0.00146458"/>
              <joint name="right_knee_joint" class="m7520_22" axis="0 1 0" range="-0.0873 2.8798"/>
              <geom name="right_knee_collision" type="capsule" size="0.04" fromto="0 0 -0.04 0 0 -0.26"/>
              <body name="right_ankle_pitch_link" pos="0 9.4445e-05 -0.30001">
                <inertial pos="-0.007269 0 0.011137" mass="0.074" diaginertia="1.89e-05 1.40805e-05 6.9195e-06"/>
                <joint name="right_ankle_pitch_joint" class="m5020x2" axis="0 1 0" range="-0.8727 0.5236"/>
                <body name="right_ankle_roll_link" pos="0 0 -0.017558">
                  <inertial pos="0.026505 0 -0.016425" mass="0.608" diaginertia="0.000217621 0.00167218 0.0016161"/>
                  <joint name="right_ankle_roll_joint" class="m5020x2" axis="1 0 0" range="-0.2618 0.2618"/>
                  <geom name="right_foot" class="foot" fromto="-0.05 -0.026 -0.025 0.12 -0.026 -0.025"/>
                  <geom name="right_foot_inner" class="foot" fromto="-0.05 0.026 -0.025 0.12 0.026 -0.025"/>
                  <site name="right_foot_site" pos="0.035 0 -0.035" size="0.01"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="waist_yaw_link" pos="0 0 0">
        <inertial pos="0.003494 0.000233 0.018034" mass="0.214" diaginertia="0.000163531 0.000107714 0.000102205"/>
        <joint name="waist_yaw_joint" class="m7520_14" axis="0 0 1" range="-2.618 2.618"/>
        <body name="waist_roll_link" pos="-0.0039635 0 0.044">
          <inertial pos="0 2.3e-05 0" mass="0.086" diaginertia="8.245e-06 7.079e-06 6.339e-06"/>
          <joint name="waist_roll_joint" class="m5020x2" axis="1 0 0" range="-0.52 0.52"/>
          <body name="torso_link" pos="0 0 0">
            <inertial pos="0.00203158 0.000339683 0.184568" mass="7.818" diaginertia="0.121847 0.109825 0.0273735"/>
            <joint name="waist_pitch_joint" class="m5020x2" axis="0 1 0" range="-0.52 0.52"/>
            <geom name="torso_collision" type="box" size="0.07 0.09 0.13" pos="0 0 0.13"/>
            <geom name="head_collision" type="capsule" size="0.07" fromto="0.01 0 0.33 0.01 0 0.42"/>
            <body name="left_shoulder_pitch_link" pos="0.0039563 0.10022 0.24778" quat="0.9902683 0.1391718 0 0">
              <inertial pos="0 0.035892 -0.011628" mass="0.718" diaginertia="0.000465864 0.000432842 0.000406394"/>
              <joint name="left_shoulder_pitch_joint" class="m5020" axis="0 1 0" range="-3.0892 2.6704"/>
              <geom name="left_shoulder_pitch_collision" type="capsule" size="0.035" fromto="0 0 0 0 0.04 -0.01"/>
              <body name="left_shoulder_roll_link" pos="0 0.038 -0.013831" quat="0.9902683 -0.1391718 0 0">
                <inertial pos="-0.000227 0.00727 -0.063243" mass="0.643" diaginertia="0.000691311 0.000618011 0.000388977"/>
                <joint name="left_shoulder_roll_joint" class="m5020" axis="1 0 0" range="-1.5882 2.2515"/>
                <geom name="left_shoulder_roll_collision" type="capsule" size="0.035" fromto="0 0 -0.01 0 0.005 -0.08"/>
                <body name="left_shoulder_yaw_link" pos="0 0.00624 -0.1032">
                  <inertial pos="0.010773 -0.002949 -0.072009" mass="0.734" diaginertia="0.00106187 0.00103217 0.000400661"/>
                  <joint name="left_shoulder_yaw_joint" class="m5020" axis="0 0 1" range="-2.618 2.618"/>
                  <geom name="left_shoulder_yaw_collision" type="capsule" size="0.03" fromto="0 0 0 0.012 0 -0.075"/>
                  <body name="left_elbow_link" pos="0.015783 0 -0.080518">
                    <inertial pos="0.064956 0.004454 -0.010062" mass="0.6" diaginertia="0.000259353 0.000443035 0.000421612"/>
                    <joint name="left_elbow_joint" class="m5020" axis="0 1 0" range="-1.0472 2.0944"/>
                    <geom name="left_elbow_collision" type="capsule" size="0.028" fromto="0.015 0 -0.005 0.09 0.0015 -0.01"/>
                    <body name="left_wrist_roll_link" pos="0.1 0.00188791 -0.01">
                      <inertial pos="0.0171394 0.000537591 0" mass="0.0854" diaginertia="3.57798e-05 5.48211e-05 4.96646e-05"/>
                      <joint name="left_wrist_roll_joint" class="m5020" axis="1 0 0" range="-1.9722 1.9722"/>
                      <body name="left_wrist_pitch_link" pos="0.038 0 0">
                        <inertial pos="0.0229999 -0.00111685 -0.00111658" mass="0.484" diaginertia="0.000164648 0.000430353 0.000429873"/>
                        <joint name="left_wrist_pitch_joint" class="m4010" axis="0 1 0" range="-1.6144 1.6144"/>
                        <body name="left_wrist_yaw_link" pos="0.046 0 0">
                          <inertial pos="0.0708244 0.000191745 0.00161742" mass="0.2546" diaginertia="0.000147566 0.000646113 0.000559993"/>
                          <joint name="left_wrist_yaw_joint" class="m4010" axis="0 0 1" range="-1.6144 1.6144"/>
                          <geom name="left_wrist_yaw_collision" type="capsule" size="0.025" fromto="0.01 0 0 0.12 0 0"/>
                          <site name="left_wrist_site" pos="0 0 0" size="0.01"/>
                          <site name="left_hand_site" pos="0.08 0 0" size="0.01"/>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
            <body name="right_shoulder_pitch_link" pos="0.0039563 -0.10022 0.24778" quat="0.9902683 -0.1391718 0 0">
              <inertial pos="0 -0.035892 -0.011628" mass="0.718" diaginertia="0.000465864 0.000432842 0.000406394"/>
              <joint name="right_shoulder_pitch_joint" class="m5020" axis="0 1 0" range="-3.0892 2.6704"/>
              <geom name="right_shoulder_pitch_collision" type="capsule" size="0.035" fromto="0 0 0 0 -0.04 -0.01"/>
              <body name="right_shoulder_roll_link" pos="0 -0.038 -0.013831" quat="0.9902683 0.1391718 0 0">
                <inertial pos="-0.000227 -0.00727 -0.063243" mass="0.643" diaginertia="0.000691311 0.000618011 0.000388977"/>
                <joint name="right_shoulder_roll_joint" class="m5020" axis="1 0 0" range="-2.2515 1.5882"/>
                <geom name="right_shoulder_roll_collision" type="capsule" size="0.035" fromto="0 0 -0.01 0 -0.005 -0.08"/>
                <body name="right_shoulder_yaw_link" pos="0 -0.00624 -0.1032">
                  <inertial pos="0.010773 0.002949 -0.072009" mass="0.734" diaginertia="0.00106187 0.00103217 0.000400661"/>
                  <joint name="right_shoulder_yaw_joint" class="m5020" axis="0 0 1" range="-2.618 2.618"/>
                  <geom name="right_shoulder_yaw_collision" type="capsule" size="0.03" fromto="0 0 0 0.012 0 -0.075"/>
                  <body name="right_elbow_link" pos="0.015783 0 -0.080518">
                    <inertial pos="0.064956 -0.004454 -0.010062" mass="0.6" diaginertia="0.000259353 0.000443035 0.000421612"/>
                    <joint name="right_elbow_joint" class="m5020" axis="0 1 0" range="-1.0472 2.0944"/>
                    <geom name="right_elbow_collision" type="capsule" size="0.028" fromto="0.015 0 -0.005 0.09 -0.0015 -0.01"/>
                    <body name="right_wrist_roll_link" pos="0.1 -0.00188791 -0.01">
                      <inertial pos="0.0171394 -0.000537591 0" mass="0.0854" diaginertia="3.57798e-05 5.48211e-05 4.96646e-05"/>
                      <joint name="right_wrist_roll_joint" class="m5020" axis="1 0 0" range="-1.9722 1.9722"/>
                      <body name="right_wrist_pitch_link" pos="0.038 0 0">
                        <inertial pos="0.0229999 0.00111685 -0.00111658" mass="0.484" diaginertia="0.000164648 0.000430353 0.000429873"/>
                        <joint name="right_wrist_pitch_joint" class="m4010" axis="0 1 0" range="-1.6144 1.6144"/>
                        <body name="right_wrist_yaw_link" pos="0.046 0 0">
                          <inertial pos="0.0708244 -0.000191745 0.00161742" mass="0.2546" diaginertia="0.000147566 0.000646113 0.000559993"/>
                          <joint name="right_wrist_yaw_joint" class="m4010" axis="0 0 1" range="-1.6144 1.6144"/>
                          <geom name="right_wrist_yaw_collision" type="capsule" size="0.025" fromto="0.01 0 0 0.12 0 0"/>
                          <site name="right_wrist_site" pos="0 0 0" size="0.01"/>
                          <site name="right_hand_site" pos="0.08 0 0" size="0.01"/>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <!-- body pairs whose geoms overlap, or come within 2.5 cm, in the home pose: adjacent links,
         pelvis-thighs (hip_pitch, hip_roll), pelvis-torso (across the waist), torso-upper arms
         (shoulder_pitch, shoulder_roll). They stay excluded if self-collision is switched on. -->
    <exclude body1="pelvis" body2="left_hip_pitch_link"/>
    <exclude body1="pelvis" body2="left_hip_roll_link"/>
    <exclude body1="left_hip_pitch_link" body2="left_hip_roll_link"/>
    <exclude body1="left_hip_roll_link" body2="left_hip_yaw_link"/>
    <exclude body1="left_hip_yaw_link" body2="left_knee_link"/>
    <exclude body1="pelvis" body2="right_hip_pitch_link"/>
    <exclude body1="pelvis" body2="right_hip_roll_link"/>
    <exclude body1="right_hip_pitch_link" body2="right_hip_roll_link"/>
    <exclude body1="right_hip_roll_link" body2="right_hip_yaw_link"/>
    <exclude body1="right_hip_yaw_link" body2="right_knee_link"/>
    <exclude body1="torso_link" body2="left_shoulder_pitch_link"/>
    <exclude body1="torso_link" body2="left_shoulder_roll_link"/>
    <exclude body1="left_shoulder_pitch_link" body2="left_shoulder_roll_link"/>
    <exclude body1="left_shoulder_roll_link" body2="left_shoulder_yaw_link"/>
    <exclude body1="left_shoulder_yaw_link" body2="left_elbow_link"/>
    <exclude body1="torso_link" body2="right_shoulder_pitch_link"/>
    <exclude body1="torso_link" body2="right_shoulder_roll_link"/>
    <exclude body1="right_shoulder_pitch_link" body2="right_shoulder_roll_link"/>
    <exclude body1="right_shoulder_roll_link" body2="right_shoulder_yaw_link"/>
    <exclude body1="right_shoulder_yaw_link" body2="right_elbow_link"/>
    <exclude body1="pelvis" body2="torso_link"/>
  </contact>

  <actuator>
    <motor name="left_hip_pitch" joint="left_hip_pitch_joint" ctrlrange="-88 88"/>
    <motor name="left_hip_roll" joint="left_hip_roll_joint" ctrlrange="-139 139"/>
    <motor name="left_hip_yaw" joint="left_hip_yaw_joint" ctrlrange="-88 88"/>
    <motor name="left_knee" joint="left_knee_joint" ctrlrange="-139 139"/>
    <motor name="left_ankle_pitch" joint="left_ankle_pitch_joint" ctrlrange="-50 50"/>
    <motor name="left_ankle_roll" joint="left_ankle_roll_joint" ctrlrange="-50 50"/>
    <motor name="right_hip_pitch" joint="right_hip_pitch_joint" ctrlrange="-88 88"/>
    <motor name="right_hip_roll" joint="right_hip_roll_joint" ctrlrange="-139 139"/>
    <motor name="right_hip_yaw" joint="right_hip_yaw_joint" ctrlrange="-88 88"/>
    <motor name="right_knee" joint="right_knee_joint" ctrlrange="-139 139"/>
    <motor name="right_ankle_pitch" joint="right_ankle_pitch_joint" ctrlrange="-50 50"/>
    <motor name="right_ankle_roll" joint="right_ankle_roll_joint" ctrlrange="-50 50"/>
    <motor name="waist_yaw" joint="waist_yaw_joint" ctrlrange="-88 88"/>
    <motor name="waist_roll" joint="waist_roll_joint" ctrlrange="-50 50"/>
    <motor name="waist_pitch" joint="waist_pitch_joint" ctrlrange="-50 50"/>
    <motor name="left_shoulder_pitch" joint="left_shoulder_pitch_joint" ctrlrange="-25 25"/>
    <motor name="left_shoulder_roll" joint="left_shoulder_roll_joint" ctrlrange="-25 25"/>
    <motor name="left_shoulder_yaw" joint="left_shoulder_yaw_joint" ctrlrange="-25 25"/>
    <motor name="left_elbow" joint="left_elbow_joint" ctrlrange="-25 25"/>
    <motor name="left_wrist_roll" joint="left_wrist_roll_joint" ctrlrange="-25 25"/>
    <motor name="left_wrist_pitch" joint="left_wrist_pitch_joint" ctrlrange="-5 5"/>
    <motor name="left_wrist_yaw" joint="left_wrist_yaw_joint" ctrlrange="-5 5"/>
    <motor name="right_shoulder_pitch" joint="right_shoulder_pitch_joint" ctrlrange="-25 25"/>
    <motor name="right_shoulder_roll" joint="right_shoulder_roll_joint" ctrlrange="-25 25"/>
    <motor name="right_shoulder_yaw" joint="right_shoulder_yaw_joint" ctrlrange="-25 25"/>
    <motor name="right_elbow" joint="right_elbow_joint" ctrlrange="-25 25"/>
    <motor name="right_wrist_roll" joint="right_wrist_roll_joint" ctrlrange="-25 25"/>
    <motor name="right_wrist_pitch" joint="right_wrist_pitch_joint" ctrlrange="-5 5"/>
    <motor name="right_wrist_yaw" joint="right_wrist_yaw_joint" ctrlrange="-5 5"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="0 0 0.7842 1 0 0 0 -0.1 0 0 0.3 -0.2 0 -0.1 0 0 0.3 -0.2 0 0 0 0 0.2 0.2 0 1.28 0 0 0 0.2 -0.2 0 1.28 0 0 0"
         ctrl="0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
