<!-- Unitree Go2, written for mushroom_loco from Unitree's published masses, inertias, link
     lengths and joint ranges (reference numbers: base 6.921 kg, hip 0.678, thigh 1.152,
     calf + foot 0.241 kg; hip offsets (±0.1934, ±0.0465, 0), hip to thigh (0, ±0.0955, 0),
     thigh and calf 0.213 m). Link inertias are diagonal approximations of the published ones.
     Primitive collision geometry: a base box, capsule thighs and calves, foot spheres (r = 0.022)
     at the calf ends. Robot geoms collide only with the floor (contype 1 / conaffinity 0).
     Actuators are torque motors (hip and thigh 23.7 N·m, calf 45.43 N·m); the position control
     mode rewrites them into PD actuators (APEX study: kp 20, kd 0.5) from the robot spec. -->
<mujoco model="unitree_go2">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.005" integrator="implicitfast"/>

  <default>
    <default class="go2">
      <joint limited="true" armature="0.01" damping="0.1" frictionloss="0.2"/>
      <default class="abduction">
        <joint range="-1.0472 1.0472"/>
      </default>
      <default class="front_thigh">
        <joint range="-1.5708 3.4907"/>
      </default>
      <default class="rear_thigh">
        <joint range="-0.5236 4.5379"/>
      </default>
      <default class="knee">
        <joint range="-2.7227 -0.83776"/>
      </default>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0" rgba="0.1 0.1 0.1 1"/>
      </default>
      <default class="collision">
        <geom contype="1" conaffinity="0" group="3" density="0" rgba="0.8 0.3 0.3 0.4"/>
      </default>
      <default class="foot">
        <geom type="sphere" size="0.022" contype="1" conaffinity="0" density="0" friction="0.8 0.02 0.01"
              rgba="0.2 0.2 0.2 1"/>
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
    <body name="base" pos="0 0 0.287" childclass="go2">
      <camera name="track" mode="trackcom" pos="0.5 -1.0 0.45" xyaxes="1 0.5 0 -0.225 0.45 1.25"/>
      <freejoint name="root"/>
      <inertial pos="0.0211 0 -0.0054" mass="6.921" fullinertia="0.02448 0.09808 0.10703 0 0.00148 0"/>
      <geom class="visual" type="box" size="0.1881 0.04675 0.057" rgba="0.85 0.85 0.85 1"/>
      <geom name="base_collision" class="collision" type="box" size="0.1881 0.04675 0.057"/>
      <site name="imu" pos="-0.02557 0 0.04232" size="0.01"/>
      <body name="FR_hip" pos="0.1934 -0.0465 0">
        <inertial pos="-0.0054 -0.00194 -0.000105" mass="0.678" diaginertia="0.00048 0.000884 0.000596"/>
        <joint name="FR_hip_joint" class="abduction" axis="1 0 0"/>
        <geom class="visual" type="cylinder" size="0.046 0.024" quat="0.707107 0.707107 0 0" rgba="0.25 0.25 0.25 1"/>
        <body name="FR_thigh" pos="0 -0.0955 0">
          <inertial pos="-0.00374 0.0223 -0.0327" mass="1.152" diaginertia="0.00584 0.0058 0.00103"/>
          <joint name="FR_thigh_joint" class="front_thigh" axis="0 1 0"/>
          <geom class="visual" type="box" size="0.0125 0.0165 0.1065" pos="0 0 -0.1065"/>
          <geom name="FR_thigh_collision" class="collision" type="capsule" size="0.022" fromto="0 0 -0.03 0 0 -0.18"/>
          <body name="FR_calf" pos="0 0 -0.213">
            <inertial pos="0.00548 0 -0.115" mass="0.241" diaginertia="0.00144 0.00146 4.2e-05"/>
            <joint name="FR_calf_joint" class="knee" axis="0 1 0"/>
            <geom class="visual" type="capsule" size="0.011" fromto="0 0 0 0 0 -0.213" rgba="0.25 0.25 0.25 1"/>
            <geom name="FR_calf_collision" class="collision" type="capsule" size="0.013" fromto="0 0 -0.02 0 0 -0.213"/>
            <geom name="FR_foot" class="foot" pos="0 0 -0.213"/>
            <site name="FR_foot_site" pos="0 0 -0.213" size="0.005"/>
          </body>
        </body>
      </body>
      <body name="FL_hip" pos="0.1934 0.0465 0">
        <inertial pos="-0.0054 0.00194 -0.000105" mass="0.678" diaginertia="0.00048 0.000884 0.000596"/>
        <joint name="FL_hip_joint" class="abduction" axis="1 0 0"/>
        <geom class="visual" type="cylinder" size="0.046 0.024" quat="0.707107 0.707107 0 0" rgba="0.25 0.25 0.25 1"/>
        <body name="FL_thigh" pos="0 0.0955 0">
          <inertial pos="-0.00374 -0.0223 -0.0327" mass="1.152" diaginertia="0.00584 0.0058 0.00103"/>
          <joint name="FL_thigh_joint" class="front_thigh" axis="0 1 0"/>
          <geom class="visual" type="box" size="0.0125 0.0165 0.1065" pos="0 0 -0.1065"/>
          <geom name="FL_thigh_collision" class="collision" type="capsule" size="0.022" fromto="0 0 -0.03 0 0 -0.18"/>
          <body name="FL_calf" pos="0 0 -0.213">
            <inertial pos="0.00548 0 -0.115" mass="0.241" diaginertia="0.00144 0.00146 4.2e-05"/>
            <joint name="FL_calf_joint" class="knee" axis="0 1 0"/>
            <geom class="visual" type="capsule" size="0.011" fromto="0 0 0 0 0 -0.213" rgba="0.25 0.25 0.25 1"/>
            <geom name="FL_calf_collision" class="collision" type="capsule" size="0.013" fromto="0 0 -0.02 0 0 -0.213"/>
            <geom name="FL_foot" class="foot" pos="0 0 -0.213"/>
            <site name="FL_foot_site" pos="0 0 -0.213" size="0.005"/>
          </body>
        </body>
      </body>
      <body name="RR_hip" pos="-0.1934 -0.0465 0">
        <inertial pos="0.0054 -0.00194 -0.000105" mass="0.678" diaginertia="0.00048 0.000884 0.000596"/>
        <joint name="RR_hip_joint" class="abduction" axis="1 0 0"/>
        <geom class="visual" type="cylinder" size="0.046 0.024" quat="0.707107 0.707107 0 0" rgba="0.25 0.25 0.25 1"/>
        <body name="RR_thigh" pos="0 -0.0955 0">
          <inertial pos="-0.00374 0.0223 -0.0327" mass="1.152" diaginertia="0.00584 0.0058 0.00103"/>
          <joint name="RR_thigh_joint" class="rear_thigh" axis="0 1 0"/>
          <geom class="visual" type="box" size="0.0125 0.0165 0.1065" pos="0 0 -0.1065"/>
          <geom name="RR_thigh_collision" class="collision" type="capsule" size="0.022" fromto="0 0 -0.03 0 0 -0.18"/>
          <body name="RR_calf" pos="0 0 -0.213">
            <inertial pos="0.00548 0 -0.115" mass="0.241" diaginertia="0.00144 0.00146 4.2e-05"/>
            <joint name="RR_calf_joint" class="knee" axis="0 1 0"/>
            <geom class="visual" type="capsule" size="0.011" fromto="0 0 0 0 0 -0.213" rgba="0.25 0.25 0.25 1"/>
            <geom name="RR_calf_collision" class="collision" type="capsule" size="0.013" fromto="0 0 -0.02 0 0 -0.213"/>
            <geom name="RR_foot" class="foot" pos="0 0 -0.213"/>
            <site name="RR_foot_site" pos="0 0 -0.213" size="0.005"/>
          </body>
        </body>
      </body>
      <body name="RL_hip" pos="-0.1934 0.0465 0">
        <inertial pos="0.0054 0.00194 -0.000105" mass="0.678" diaginertia="0.00048 0.000884 0.000596"/>
        <joint name="RL_hip_joint" class="abduction" axis="1 0 0"/>
        <geom class="visual" type="cylinder" size="0.046 0.024" quat="0.707107 0.707107 0 0" rgba="0.25 0.25 0.25 1"/>
        <body name="RL_thigh" pos="0 0.0955 0">
          <inertial pos="-0.00374 -0.0223 -0.0327" mass="1.152" diaginertia="0.00584 0.0058 0.00103"/>
          <joint name="RL_thigh_joint" class="rear_thigh" axis="0 1 0"/>
          <geom class="visual" type="box" size="0.0125 0.0165 0.1065" pos="0 0 -0.1065"/>
          <geom name="RL_thigh_collision" class="collision" type="capsule" size="0.022" fromto="0 0 -0.03 0 0 -0.18"/>
          <body name="RL_calf" pos="0 0 -0.213">
            <inertial pos="0.00548 0 -0.115" mass="0.241" diaginertia="0.00144 0.00146 4.2e-05"/>
            <joint name="RL_calf_joint" class="knee" axis="0 1 0"/>
            <geom class="visual" type="capsule" size="0.011" fromto="0 0 0 0 0 -0.213" rgba="0.25 0.25 0.25 1"/>
            <geom name="RL_calf_collision" class="collision" type="capsule" size="0.013" fromto="0 0 -0.02 0 0 -0.213"/>
            <geom name="RL_foot" class="foot" pos="0 0 -0.213"/>
            <site name="RL_foot_site" pos="0 0 -0.213" size="0.005"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="FR_hip" joint="FR_hip_joint" ctrlrange="-23.7 23.7"/>
    <motor name="FR_thigh" joint="FR_thigh_joint" ctrlrange="-23.7 23.7"/>
    <motor name="FR_calf" joint="FR_calf_joint" ctrlrange="-45.43 45.43"/>
    <motor name="FL_hip" joint="FL_hip_joint" ctrlrange="-23.7 23.7"/>
    <motor name="FL_thigh" joint="FL_thigh_joint" ctrlrange="-23.7 23.7"/>
    <motor name="FL_calf" joint="FL_calf_joint" ctrlrange="-45.43 45.43"/>
    <motor name="RR_hip" joint="RR_hip_joint" ctrlrange="-23.7 23.7"/>
    <motor name="RR_thigh" joint="RR_thigh_joint" ctrlrange="-23.7 23.7"/>
    <motor name="RR_calf" joint="RR_calf_joint" ctrlrange="-45.43 45.43"/>
    <motor name="RL_hip" joint="RL_hip_joint" ctrlrange="-23.7 23.7"/>
    <motor name="RL_thigh" joint="RL_thigh_joint" ctrlrange="-23.7 23.7"/>
    <motor name="RL_calf" joint="RL_calf_joint" ctrlrange="-45.43 45.43"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="0 0 0.287 1 0 0 0 0 0.9 -1.8 0 0.9 -1.8 0 0.9 -1.8 0 0.9 -1.8" ctrl="0 0 0 0 0 0 0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
