<!--
  stationarm: a symmetric 7-DOF walking arm on a space-station module, in zero gravity.

  Scale: about 1/20 of the Chinese Space Station's Tianhe core module and its arm. The module is
  0.83 m long (large section radius 0.105 m, small section radius 0.07 m) along the world x axis.
  The arm spans 0.62 m from foot latch to foot latch when straight.

  Conventions the code relies on (see ARCHITECTURE.md):
  - a socket is a body `socket_<name>` with a site `socket_<name>_latch` whose z axis is the
    socket axis (outward normal of the hull);
  - the feet are bodies `foot_a` / `foot_b` with sites `foot_a_latch` / `foot_b_latch`; a foot's
    latch frame coincides with a socket's latch frame when docked (its z axis points into the
    arm);
  - one weld `weld_<foot>_<socket>` per (foot, socket) pair, body1 = socket, body2 = foot;
    exactly one is active at start;
  - one position actuator per joint, named after the joint.
  Body frames of feet and sockets are their latch frames, so a docked weld has relpose identity.
-->
<mujoco model="stationarm">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.001" gravity="0 0 0" integrator="implicitfast"/>

  <visual>
    <global offwidth="1920" offheight="1080" azimuth="120" elevation="-25"/>
    <quality shadowsize="2048" offsamples="8"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>
    <map znear="0.01"/>
  </visual>

  <asset>
    <texture name="space" type="skybox" builtin="gradient" rgb1="0.05 0.07 0.15" rgb2="0 0 0"
             width="256" height="256"/>
    <texture name="hull" type="2d" builtin="checker" rgb1="0.86 0.86 0.82" rgb2="0.78 0.78 0.74"
             width="256" height="256"/>
    <material name="hull" texture="hull" texrepeat="6 2" specular="0.3" shininess="0.3"/>
    <material name="hull_small" rgba="0.82 0.82 0.78 1" specular="0.3"/>
    <material name="panel" rgba="0.12 0.16 0.35 1" specular="0.6"/>
    <material name="socket" rgba="0.85 0.35 0.1 1"/>
    <material name="boom" rgba="0.93 0.93 0.95 1" specular="0.5"/>
    <material name="joint" rgba="0.3 0.32 0.36 1" specular="0.4"/>
    <material name="foot" rgba="0.85 0.68 0.2 1" specular="0.5"/>

    <!-- AprilTags (tag36h11, `walk tag ID` writes them): one per socket, id in the name. -->
    <texture name="tag36h11_0" type="2d" file="tags/tag36h11_0.png"/>
    <material name="tag_0" texture="tag36h11_0" specular="0" shininess="0"/>
    <texture name="tag36h11_1" type="2d" file="tags/tag36h11_1.png"/>
    <material name="tag_1" texture="tag36h11_1" specular="0" shininess="0"/>
    <texture name="tag36h11_2" type="2d" file="tags/tag36h11_2.png"/>
    <material name="tag_2" texture="tag36h11_2" specular="0" shininess="0"/>
    <texture name="tag36h11_3" type="2d" file="tags/tag36h11_3.png"/>
    <material name="tag_3" texture="tag36h11_3" specular="0" shininess="0"/>
    <texture name="tag36h11_4" type="2d" file="tags/tag36h11_4.png"/>
    <material name="tag_4" texture="tag36h11_4" specular="0" shininess="0"/>
    <texture name="tag36h11_5" type="2d" file="tags/tag36h11_5.png"/>
    <material name="tag_5" texture="tag36h11_5" specular="0" shininess="0"/>
    <texture name="tag36h11_6" type="2d" file="tags/tag36h11_6.png"/>
    <material name="tag_6" texture="tag36h11_6" specular="0" shininess="0"/>
  </asset>

  <default>
    <default class="station">
      <geom contype="1" conaffinity="2" group="0"/>
    </default>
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
    <default class="tag">
      <geom type="box" size="0.009 0.009 0.0005" contype="0" conaffinity="0" rgba="1 1 1 1"/>
    </default>
    <default class="socket">
      <geom type="cylinder" size="0.026" material="socket" contype="1" conaffinity="2"/>
      <site type="box" size="0.004 0.004 0.001" rgba="0.1 0.9 0.1 1" group="3"/>
    </default>
    <default class="latch">
      <equality solref="0.002 1" solimp="0.99 0.999 0.001"/>
    </default>
  </default>

  <worldbody>
    <light name="sun" directional="true" pos="1 -1 2" dir="-0.4 0.5 -1" diffuse="0.8 0.8 0.75"/>

    <!-- The station module, static in the world. -->
    <body name="station">
      <geom name="hull_large" class="station" type="cylinder" fromto="-0.10 0 0 0.35 0 0"
            size="0.105" material="hull"/>
      <geom name="hull_small" class="station" type="cylinder" fromto="-0.48 0 0 -0.10 0 0"
            size="0.07" material="hull_small"/>
      <geom name="node" class="station" type="sphere" pos="0.38 0 0" size="0.075"
            material="hull_small"/>
      <geom name="panel_port" class="station" type="box" pos="-0.40 0.24 0" size="0.05 0.16 0.003"
            material="panel"/>
      <geom name="panel_starboard" class="station" type="box" pos="-0.40 -0.24 0"
            size="0.05 0.16 0.003" material="panel"/>
    </body>
    <body name="view_target" pos="0.09 0.07 0.05"/>

    <!-- Base sockets: body frame = latch frame, z = socket axis (outward normal). -->
    <!-- s0: top of the large section -->
    <body name="socket_s0" pos="0 0 0.115" childclass="socket">
      <geom name="socket_s0" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_s0_latch"/>
      <geom name="socket_s0_tag" class="tag" pos="0.039 0 -0.001" material="tag_0"/>
    </body>
    <!-- s1: +y side, axis orthogonal to s0 -->
    <body name="socket_s1" pos="0.25 0.115 0" euler="-90 0 180" childclass="socket">
      <geom name="socket_s1" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_s1_latch"/>
      <geom name="socket_s1_tag" class="tag" pos="0.039 0 -0.001" material="tag_1"/>
    </body>
    <!-- s2: +y side, straight along the module from s1 -->
    <body name="socket_s2" pos="-0.05 0.115 0" euler="-90 0 0" childclass="socket">
      <geom name="socket_s2" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_s2_latch"/>
      <geom name="socket_s2_tag" class="tag" pos="0.039 0 -0.001" material="tag_2"/>
    </body>
    <!-- s3: top of the small section -->
    <body name="socket_s3" pos="-0.30 0 0.08" childclass="socket">
      <geom name="socket_s3" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_s3_latch"/>
      <geom name="socket_s3_tag" class="tag" pos="0.039 0 -0.001" material="tag_3"/>
    </body>
    <!-- s4: underside of the large section -->
    <body name="socket_s4" pos="0.10 0 -0.115" euler="180 0 0" childclass="socket">
      <geom name="socket_s4" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_s4_latch"/>
      <geom name="socket_s4_tag" class="tag" pos="0.039 0 -0.001" material="tag_4"/>
    </body>
    <!-- s5: -y side -->
    <body name="socket_s5" pos="0.25 -0.115 0" euler="90 0 0" childclass="socket">
      <geom name="socket_s5" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_s5_latch"/>
      <geom name="socket_s5_tag" class="tag" pos="0.039 0 -0.001" material="tag_5"/>
    </body>
    <!-- s6: top, near the node -->
    <body name="socket_s6" pos="0.30 0 0.115" childclass="socket">
      <geom name="socket_s6" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_s6_latch"/>
      <geom name="socket_s6_tag" class="tag" pos="0.039 0 -0.001" material="tag_6"/>
    </body>

    <!-- The arm. Its root (foot_a) floats: whichever weld is active holds it. In the straight
         configuration every joint lies on foot_a's z axis: roll z, yaw x, pitch y, elbow y,
         wrist pitch y, wrist yaw x, wrist roll z; foot_b is foot_a turned by 180 deg about x. -->
    <body name="foot_a" pos="0 0 0.115" childclass="arm">
      <freejoint name="root"/>
      <site name="foot_a_latch" type="box" size="0.004 0.004 0.001" rgba="0.1 0.9 0.1 1" group="3"/>
      <geom name="foot_a_plate" class="foot" fromto="0 0 0 0 0 0.02"/>
      <camera name="foot_a_camera" pos="0.039 0 0.025" fovy="60"/>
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
                      <site name="foot_b_latch" type="box" size="0.004 0.004 0.001"
                            rgba="0.1 0.9 0.1 1" group="3"/>
                      <geom name="foot_b_plate" class="foot" fromto="0 0 0 0 0 0.02"/>
                      <camera name="foot_b_camera" pos="0.039 0 0.025" fovy="60"/>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>

    <camera name="overview" mode="targetbody" target="view_target" pos="0.55 0.80 0.50"/>
    <camera name="side" mode="targetbody" target="view_target" pos="0.09 1.05 0.12"/>
    <camera name="top" pos="0 0.05 1.3" xyaxes="1 0 0 0 1 0"/>
  </worldbody>

  <contact>
    <exclude body1="foot_a" body2="socket_s0"/>
    <exclude body1="foot_a" body2="socket_s1"/>
    <exclude body1="foot_a" body2="socket_s2"/>
    <exclude body1="foot_a" body2="socket_s3"/>
    <exclude body1="foot_a" body2="socket_s4"/>
    <exclude body1="foot_a" body2="socket_s5"/>
    <exclude body1="foot_a" body2="socket_s6"/>
    <exclude body1="foot_b" body2="socket_s0"/>
    <exclude body1="foot_b" body2="socket_s1"/>
    <exclude body1="foot_b" body2="socket_s2"/>
    <exclude body1="foot_b" body2="socket_s3"/>
    <exclude body1="foot_b" body2="socket_s4"/>
    <exclude body1="foot_b" body2="socket_s5"/>
    <exclude body1="foot_b" body2="socket_s6"/>
  </contact>

  <equality>
    <!-- Latches (electromagnets). solref ~2x timestep with a hard solimp keeps the held foot
         within a fraction of a millimetre under the arm's reaction forces (see ENV notes). -->
    <weld name="weld_a_s0" body1="socket_s0" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="true" class="latch"/>
    <weld name="weld_a_s1" body1="socket_s1" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_a_s2" body1="socket_s2" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_a_s3" body1="socket_s3" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_a_s4" body1="socket_s4" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_a_s5" body1="socket_s5" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_a_s6" body1="socket_s6" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_s0" body1="socket_s0" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_s1" body1="socket_s1" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_s2" body1="socket_s2" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_s3" body1="socket_s3" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_s4" body1="socket_s4" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_s5" body1="socket_s5" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_s6" body1="socket_s6" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
  </equality>

  <actuator>
    <position name="shoulder_roll" joint="shoulder_roll" class="arm"/>
    <position name="shoulder_yaw" joint="shoulder_yaw" class="arm"/>
    <position name="shoulder_pitch" joint="shoulder_pitch" class="arm"/>
    <position name="elbow_pitch" joint="elbow_pitch" class="arm"/>
    <position name="wrist_pitch" joint="wrist_pitch" class="arm"/>
    <position name="wrist_yaw" joint="wrist_yaw" class="arm"/>
    <position name="wrist_roll" joint="wrist_roll" class="arm"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="0 0 0.115 1 0 0 0  0 0 0.5235988 1.7453293 0.8726646 0 0"
         ctrl="0 0 0.5235988 1.7453293 0.8726646 0 0"/>
  </keyframe>
</mujoco>
