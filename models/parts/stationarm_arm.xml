<!--
  The stationarm's arm alone, as a plain MJCF arm: the 7-DOF symmetric arm of `stationarm.xml`
  (bodies, hinge joints with their ranges, geoms), without a free joint, latch sites, cameras,
  welds, servos or keyframe. `walk model compose` adds those (see `models/README.md`,
  "Compose a model"); composed onto `module_station.xml` it is the shipped model again.
-->
<mujoco model="stationarm_arm">
  <compiler angle="degree" autolimits="true"/>
  <asset>
    <material name="boom" rgba="0.93 0.93 0.95 1" specular="0.5"/>
    <material name="joint" rgba="0.3 0.32 0.36 1" specular="0.4"/>
    <material name="foot" rgba="0.85 0.68 0.2 1" specular="0.5"/>
  </asset>
  <default>
    <default class="arm">
      <geom contype="2" conaffinity="1" density="1500" group="1"/>
      <joint type="hinge" damping="0.05" armature="0.002"/>
      <position kp="40" kv="2.5" inheritrange="1"/>
      <default class="housing">
        <geom type="cylinder" size="0.018" material="joint"/>
      </default>
      <default class="boom">
        <geom type="cylinder" size="0.011" material="boom"/>
      </default>
      <default class="foot">
        <geom type="cylinder" size="0.022" material="foot"/>
      </default>
    </default>
  </default>
  <worldbody>
    <!-- The arm, rooted at foot_a (composing gives it its free joint). In the straight
         configuration every joint lies on foot_a's z axis: roll z, yaw x, pitch y, elbow y,
         wrist pitch y, wrist yaw x, wrist roll z; foot_b is foot_a turned by 180 deg about x. -->
    <body name="foot_a" childclass="arm">
      <geom name="foot_a_plate" class="foot" fromto="0 0 0 0 0 0.02"/>
      <body name="shoulder_roll_link" pos="0 0 0.025">
        <joint name="shoulder_roll" axis="0 0 1" range="-270 270"/>
        <geom name="shoulder_roll_housing" class="housing" fromto="0 0 -0.005 0 0 0.035"/>
        <body name="shoulder_yaw_link" pos="0 0 0.035">
          <joint name="shoulder_yaw" axis="1 0 0" range="-120 120"/>
          <geom name="shoulder_yaw_housing" class="housing" fromto="-0.02 0 0 0.02 0 0"/>
          <geom name="shoulder_link" class="boom" size="0.014" fromto="0 0 0 0 0 0.035"/>
          <body name="shoulder_pitch_link" pos="0 0 0.035">
            <joint name="shoulder_pitch" axis="0 1 0" range="-150 150"/>
            <geom name="shoulder_pitch_housing" class="housing" fromto="0 -0.02 0 0 0.02 0"/>
            <geom name="upper_boom" class="boom" fromto="0 0 0.015 0 0 0.2"/>
            <body name="elbow_link" pos="0 0 0.215">
              <joint name="elbow_pitch" axis="0 1 0" range="-160 160"/>
              <geom name="elbow_housing" class="housing" size="0.02" fromto="0 -0.022 0 0 0.022 0"/>
              <geom name="lower_boom" class="boom" fromto="0 0 0.015 0 0 0.2"/>
              <body name="wrist_pitch_link" pos="0 0 0.215">
                <joint name="wrist_pitch" axis="0 1 0" range="-150 150"/>
                <geom name="wrist_pitch_housing" class="housing" fromto="0 -0.02 0 0 0.02 0"/>
                <geom name="wrist_link" class="boom" size="0.014" fromto="0 0 0 0 0 0.035"/>
                <body name="wrist_yaw_link" pos="0 0 0.035">
                  <joint name="wrist_yaw" axis="1 0 0" range="-120 120"/>
                  <geom name="wrist_yaw_housing" class="housing" fromto="-0.02 0 0 0.02 0 0"/>
                  <body name="wrist_roll_link" pos="0 0 0.035">
                    <joint name="wrist_roll" axis="0 0 1" range="-270 270"/>
                    <geom name="wrist_roll_housing" class="housing" fromto="0 0 -0.035 0 0 0.005"/>
                    <body name="foot_b" pos="0 0 0.025" quat="0 1 0 0">
                      <geom name="foot_b_plate" class="foot" fromto="0 0 0 0 0 0.02"/>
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
</mujoco>
