<!-- Unitree A1, written for mushroom_loco from Unitree's published masses, inertias, link
     lengths and joint ranges. Primitive collision geometry: a trunk box, capsule thighs and
     calves, and foot spheres (r = 0.02) at the calf ends. Robot geoms collide only with the
     floor (contype 1 / conaffinity 0 against a floor with conaffinity 1).
     Actuators here are torque motors (±34 N·m, the thesis's torque model); the position
     control mode rewrites them into PD position actuators from the robot spec. -->
<mujoco model="unitree_a1">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="implicitfast"/>

  <default>
    <default class="a1">
      <joint limited="true" armature="0.01" frictionloss="0.2"/>
      <default class="abduction">
        <joint damping="1" range="-0.802851 0.802851"/>
      </default>
      <default class="hip">
        <joint damping="2" range="-1.0472 4.18879"/>
      </default>
      <default class="knee">
        <joint damping="2" range="-2.69653 -0.916298"/>
      </default>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0" rgba="0.1 0.1 0.1 1"/>
      </default>
      <default class="collision">
        <geom contype="1" conaffinity="0" group="3" density="0" rgba="0.8 0.3 0.3 0.4"/>
      </default>
      <default class="foot">
        <geom type="sphere" size="0.02" contype="1" conaffinity="0" density="0" friction="0.8 0.02 0.01"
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
    <body name="trunk" pos="0 0 0.27" childclass="a1">
      <camera name="track" mode="trackcom" pos="0.5 -1.0 0.45" xyaxes="1 0.5 0 -0.225 0.45 1.25"/>
      <freejoint name="root"/>
      <inertial pos="0 0.0041 -0.0005" mass="4.713" diaginertia="0.01585 0.0378 0.04565"/>
      <geom class="visual" type="box" size="0.1335 0.097 0.057" rgba="0.85 0.85 0.85 1"/>
      <geom name="trunk_collision" class="collision" type="box" size="0.1335 0.066 0.057"/>
      <site name="imu" pos="0 0 0" size="0.01"/>
      <body name="FR_hip" pos="0.183 -0.047 0">
        <inertial pos="-0.003311 -0.000635 3.1e-05" mass="0.696" diaginertia="0.000469246 0.00080749 0.000552929"/>
        <joint name="FR_hip_joint" class="abduction" axis="1 0 0"/>
        <geom class="visual" type="cylinder" size="0.046 0.02" quat="0.707107 0.707107 0 0" rgba="0.25 0.25 0.25 1"/>
        <body name="FR_thigh" pos="0 -0.08505 0">
          <inertial pos="-0.003237 0.022327 -0.027326" mass="1.013" diaginertia="0.005529065 0.005139339 0.001367788"/>
          <joint name="FR_thigh_joint" class="hip" axis="0 1 0"/>
          <geom class="visual" type="box" size="0.0125 0.0165 0.1" pos="0 0 -0.1"/>
          <geom name="FR_thigh_collision" class="collision" type="capsule" size="0.02" fromto="0 0 -0.03 0 0 -0.17"/>
          <body name="FR_calf" pos="0 0 -0.2">
            <inertial pos="0.006435 0 -0.107388" mass="0.226" diaginertia="0.002997972 0.003014022 3.2426e-05"/>
            <joint name="FR_calf_joint" class="knee" axis="0 1 0"/>
            <geom class="visual" type="capsule" size="0.01" fromto="0 0 0 0 0 -0.2" rgba="0.25 0.25 0.25 1"/>
            <geom name="FR_calf_collision" class="collision" type="capsule" size="0.012" fromto="0 0 -0.02 0 0 -0.2"/>
            <geom name="FR_foot" class="foot" pos="0 0 -0.2"/>
            <site name="FR_foot_site" pos="0 0 -0.2" size="0.005"/>
          </body>
        </body>
      </body>
      <body name="FL_hip" pos="0.183 0.047 0">
        <inertial pos="-0.003311 0.000635 3.1e-05" mass="0.696" diaginertia="0.000469246 0.00080749 0.000552929"/>
        <joint name="FL_hip_joint" class="abduction" axis="1 0 0"/>
        <geom class="visual" type="cylinder" size="0.046 0.02" quat="0.707107 0.707107 0 0" rgba="0.25 0.25 0.25 1"/>
        <body name="FL_thigh" pos="0 0.08505 0">
          <inertial pos="-0.003237 -0.022327 -0.027326" mass="1.013" diaginertia="0.005529065 0.005139339 0.001367788"/>
          <joint name="FL_thigh_joint" class="hip" axis="0 1 0"/>
          <geom class="visual" type="box" size="0.0125 0.0165 0.1" pos="0 0 -0.1"/>
          <geom name="FL_thigh_collision" class="collision" type="capsule" size="0.02" fromto="0 0 -0.03 0 0 -0.17"/>
          <body name="FL_calf" pos="0 0 -0.2">
            <inertial pos="0.006435 0 -0.107388" mass="0.226" diaginertia="0.002997972 0.003014022 3.2426e-05"/>
            <joint name="FL_calf_joint" class="knee" axis="0 1 0"/>
            <geom class="visual" type="capsule" size="0.01" fromto="0 0 0 0 0 -0.2" rgba="0.25 0.25 0.25 1"/>
            <geom name="FL_calf_collision" class="collision" type="capsule" size="0.012" fromto="0 0 -0.02 0 0 -0.2"/>
            <geom name="FL_foot" class="foot" pos="0 0 -0.2"/>
            <site name="FL_foot_site" pos="0 0 -0.2" size="0.005"/>
          </body>
        </body>
      </body>
      <body name="RR_hip" pos="-0.183 -0.047 0">
        <inertial pos="0.003311 -0.000635 3.1e-05" mass="0.696" diaginertia="0.000469246 0.00080749 0.000552929"/>
        <joint name="RR_hip_joint" class="abduction" axis="1 0 0"/>
        <geom class="visual" type="cylinder" size="0.046 0.02" quat="0.707107 0.707107 0 0" rgba="0.25 0.25 0.25 1"/>
        <body name="RR_thigh" pos="0 -0.08505 0">
          <inertial pos="-0.003237 0.022327 -0.027326" mass="1.013" diaginertia="0.005529065 0.005139339 0.001367788"/>
          <joint name="RR_thigh_joint" class="hip" axis="0 1 0"/>
          <geom class="visual" type="box" size="0.0125 0.0165 0.1" pos="0 0 -0.1"/>
          <geom name="RR_thigh_collision" class="collision" type="capsule" size="0.02" fromto="0 0 -0.03 0 0 -0.17"/>
          <body name="RR_calf" pos="0 0 -0.2">
            <inertial pos="0.006435 0 -0.107388" mass="0.226" diaginertia="0.002997972 0.003014022 3.2426e-05"/>
            <joint name="RR_calf_joint" class="knee" axis="0 1 0"/>
            <geom class="visual" type="capsule" size="0.01" fromto="0 0 0 0 0 -0.2" rgba="0.25 0.25 0.25 1"/>
            <geom name="RR_calf_collision" class="collision" type="capsule" size="0.012" fromto="0 0 -0.02 0 0 -0.2"/>
            <geom name="RR_foot" class="foot" pos="0 0 -0.2"/>
            <site name="RR_foot_site" pos="0 0 -0.2" size="0.005"/>
          </body>
        </body>
      </body>
      <body name="RL_hip" pos="-0.183 0.047 0">
        <inertial pos="0.003311 0.000635 3.1e-05" mass="0.696" diaginertia="0.000469246 0.00080749 0.000552929"/>
        <joint name="RL_hip_joint" class="abduction" axis="1 0 0"/>
        <geom class="visual" type="cylinder" size="0.046 0.02" quat="0.707107 0.707107 0 0" rgba="0.25 0.25 0.25 1"/>
        <body name="RL_thigh" pos="0 0.08505 0">
          <inertial pos="-0.003237 -0.022327 -0.027326" mass="1.013" diaginertia="0.005529065 0.005139339 0.001367788"/>
          <joint name="RL_thigh_joint" class="hip" axis="0 1 0"/>
          <geom class="visual" type="box" size="0.0125 0.0165 0.1" pos="0 0 -0.1"/>
          <geom name="RL_thigh_collision" class="collision" type="capsule" size="0.02" fromto="0 0 -0.03 0 0 -0.17"/>
          <body name="RL_calf" pos="0 0 -0.2">
            <inertial pos="0.006435 0 -0.107388" mass="0.226" diaginertia="0.002997972 0.003014022 3.2426e-05"/>
            <joint name="RL_calf_joint" class="knee" axis="0 1 0"/>
            <geom class="visual" type="capsule" size="0.01" fromto="0 0 0 0 0 -0.2" rgba="0.25 0.25 0.25 1"/>
            <geom name="RL_calf_collision" class="collision" type="capsule" size="0.012" fromto="0 0 -0.02 0 0 -0.2"/>
            <geom name="RL_foot" class="foot" pos="0 0 -0.2"/>
            <site name="RL_foot_site" pos="0 0 -0.2" size="0.005"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="FR_hip" joint="FR_hip_joint" ctrlrange="-34 34"/>
    <motor name="FR_thigh" joint="FR_thigh_joint" ctrlrange="-34 34"/>
    <motor name="FR_calf" joint="FR_calf_joint" ctrlrange="-34 34"/>
    <motor name="FL_hip" joint="FL_hip_joint" ctrlrange="-34 34"/>
    <motor name="FL_thigh" joint="FL_thigh_joint" ctrlrange="-34 34"/>
    <motor name="FL_calf" joint="FL_calf_joint" ctrlrange="-34 34"/>
    <motor name="RR_hip" joint="RR_hip_joint" ctrlrange="-34 34"/>
    <motor name="RR_thigh" joint="RR_thigh_joint" ctrlrange="-34 34"/>
    <motor name="RR_calf" joint="RR_calf_joint" ctrlrange="-34 34"/>
    <motor name="RL_hip" joint="RL_hip_joint" ctrlrange="-34 34"/>
    <motor name="RL_thigh" joint="RL_thigh_joint" ctrlrange="-34 34"/>
    <motor name="RL_calf" joint="RL_calf_joint" ctrlrange="-34 34"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="0 0 0.27 1 0 0 0 0 0.9 -1.8 0 0.9 -1.8 0 0.9 -1.8 0 0.9 -1.8" ctrl="0 0 0 0 0 0 0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
