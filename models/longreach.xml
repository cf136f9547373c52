<!--
  longreach: a second symmetric 7-DOF walking arm, of other proportions than the stationarm, on a
  larger station module, in zero gravity. It exists to show that the harness reads the arm from
  the model (joints, axes, anchors, limits, servos, feet, home posture) instead of assuming the
  stationarm; run it with scenarios/longreach.toml.

  Scale: the module is about 1.5x the stationarm's: 1.27 m long along the world x axis (large
  section radius 0.16 m, small section radius 0.105 m, a node and two solar panels). The arm spans
  0.94 m from foot latch to foot latch when straight (the stationarm: 0.62 m).

  What differs from the stationarm (models/stationarm.xml):
  - joints j1 ... j7 (foot_left to foot_right): roll z, yaw x, pitch y, elbow y, pitch y, yaw x,
    roll z, the same axis sequence with other spacings: in the straight configuration the joints
    sit on foot_left's z axis at 30 (j1), 80 (j2), 140 (j3), 470 (j4), 800 (j5), 860 (j6),
    910 mm (j7) and foot_right's latch at 940 mm (stationarm: 25, 60, 95, 310, 525, 560, 595,
    620 mm);
  - two 330 mm booms (stationarm: 215 mm pitch to pitch) and a 45 mm lateral offset at the elbow:
    the lower boom, wrist and foot_right lie 45 mm to the +y side of foot_left's axis (along the
    elbow axis), so the booms pass side by side and the elbow folds to 170 deg (stationarm: no
    offset, 160 deg). In D-H terms the elbow has d = 45 mm; the stationarm's chain has none;
  - the feet are foot_left / foot_right (a scenario sets [arm] foot_a = "left",
    foot_b = "right"), welds weld_left_<socket> / weld_right_<socket>;
  - sockets have names, not numbers (top_aft, top_fwd, port_fwd, port_aft, small_top, keel,
    stbd), and each socket's heading about its axis is chosen for this arm;
  - mass 1.15 kg (stationarm 0.82 kg): booms are thin-walled tubes (density 600 for the solid
    cylinder), the rest density 1000; servos kp 80, kv 6, damping 0.1, armature 0.003
    (stationarm: kp 40, kv 2.5, 0.05, 0.002). Straight, the arm's inertia about its shoulder
    pitch is 0.24 kg m^2 (stationarm 0.074). kv balances the heavy mode of the booms about the
    base joints (decay ~ kv / 2I) against the light, overdamped wrist modes (decay ~ kp / kv);
    with these gains the slowest servo mode decays at 6.3 /s at worst, 11.8 /s typically, with
    a damping ratio >= 0.49 (linearised, 40 random postures; stationarm 8.5 / 15.5 /s, >= 0.52),
    so the arm comes to rest in the 0.5 s settle time. The first try (density 1500, kp 60,
    kv 4: 2.5 / 4.6 /s, ratio 0.29) still rang after the settle and landed 0.04 mm off.

  Conventions the harness relies on (the same as the stationarm's; see ARCHITECTURE.md):
  - a socket is a body `socket_<name>` with a site `socket_<name>_latch` whose z axis is the
    socket axis (outward normal of the hull);
  - the feet are bodies `foot_<a>` / `foot_<b>` (here foot_left / foot_right) with sites
    `foot_<a>_latch` / `foot_<b>_latch`; a foot's latch frame coincides with a socket's latch
    frame when docked (its z axis points into the arm);
  - one weld `weld_<foot>_<socket>` per (foot, socket) pair, body1 = socket, body2 = foot;
    exactly one is active at start;
  - the arm's root body (foot_left) floats on a free joint, held only by its latch welds; every
    other joint of the arm's tree is a hinge on the path between the two latch sites; no
    equality constraint joins two arm bodies;
  - one position actuator per joint, bound to it by its `joint` attribute;
  - a keyframe `home`: the start posture with foot_left as base (the posture for foot_right as
    base is derived by the arm's symmetry).
  Body frames of feet and sockets are their latch frames, so a docked weld has relpose identity.
-->
<mujoco model="longreach">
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
    <material name="hull" texture="hull" texrepeat="8 3" specular="0.3" shininess="0.3"/>
    <material name="hull_small" rgba="0.82 0.82 0.78 1" specular="0.3"/>
    <material name="panel" rgba="0.12 0.16 0.35 1" specular="0.6"/>
    <material name="socket" rgba="0.85 0.35 0.1 1"/>
    <material name="boom" rgba="0.93 0.93 0.95 1" specular="0.5"/>
    <material name="joint" rgba="0.3 0.32 0.36 1" specular="0.4"/>
    <material name="foot" rgba="0.2 0.62 0.85 1" specular="0.5"/>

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
    <!-- Arm geoms collide with the station only (contype 2 / conaffinity 1 against the
         station's 1 / 2); the planner checks the arm's own links by distance. -->
    <default class="arm">
      <geom contype="2" conaffinity="1" density="1000" group="1"/>
      <joint type="hinge" damping="0.1" armature="0.003"/>
      <position kp="80" kv="6" inheritrange="1"/>
      <default class="housing">
        <geom type="cylinder" size="0.024" material="joint"/>
      </default>
      <default class="boom">
        <geom type="cylinder" size="0.015" material="boom" density="600"/>
      </default>
      <default class="foot">
        <geom type="cylinder" size="0.03" material="foot"/>
      </default>
    </default>
    <default class="tag">
      <geom type="box" size="0.012 0.012 0.0005" contype="0" conaffinity="0" rgba="1 1 1 1"/>
    </default>
    <default class="socket">
      <geom type="cylinder" size="0.036" material="socket" contype="1" conaffinity="2"/>
      <site type="box" size="0.006 0.006 0.001" rgba="0.1 0.9 0.1 1" group="3"/>
    </default>
    <default class="latch">
      <equality solref="0.002 1" solimp="0.99 0.999 0.001"/>
    </default>
  </default>

  <worldbody>
    <light name="sun" directional="true" pos="1.5 -1.5 3" dir="-0.4 0.5 -1" diffuse="0.8 0.8 0.75"/>

    <!-- The station module, static in the world. -->
    <body name="station">
      <geom name="hull_large" class="station" type="cylinder" fromto="-0.15 0 0 0.55 0 0"
            size="0.16" material="hull"/>
      <geom name="hull_small" class="station" type="cylinder" fromto="-0.72 0 0 -0.15 0 0"
            size="0.105" material="hull_small"/>
      <geom name="node" class="station" type="sphere" pos="0.60 0 0" size="0.115"
            material="hull_small"/>
      <geom name="panel_port" class="station" type="box" pos="-0.60 0.36 0" size="0.075 0.24 0.004"
            material="panel"/>
      <geom name="panel_starboard" class="station" type="box" pos="-0.60 -0.36 0"
            size="0.075 0.24 0.004" material="panel"/>
    </body>
    <body name="view_target" pos="0.0 0.15 0.15"/>

    <!-- Base sockets: body frame = latch frame, z = socket axis (outward normal). Each latch
         frame sits 15 mm out from the hull; the socket's disc reaches 5 mm into the hull. A
         socket's heading (its x axis about z) decides how the foot must turn to dock: the
         headings here suit this arm (port_fwd with the stationarm's s1 heading, euler
         "-90 0 180", needs j2 on its -120 deg limit from top_aft). -->
    <!-- top_aft: top of the large section -->
    <body name="socket_top_aft" pos="0.05 0 0.175" childclass="socket">
      <geom name="socket_top_aft" fromto="0 0 -0.02 0 0 -0.0005"/>
      <site name="socket_top_aft_latch"/>
      <geom name="socket_top_aft_tag" class="tag" pos="0.052 0 -0.001" material="tag_0"/>
    </body>
    <!-- port_fwd: +y side of the large section, axis orthogonal to top_aft's; x axis +z -->
    <body name="socket_port_fwd" pos="0.43 0.175 0" euler="-90 0 -90" childclass="socket">
      <geom name="socket_port_fwd" fromto="0 0 -0.02 0 0 -0.0005"/>
      <site name="socket_port_fwd_latch"/>
      <geom name="socket_port_fwd_tag" class="tag" pos="0.052 0 -0.001" material="tag_1"/>
    </body>
    <!-- port_aft: +y side, 0.45 m straight along the module from port_fwd; x axis +x -->
    <body name="socket_port_aft" pos="-0.02 0.175 0" euler="-90 0 0" childclass="socket">
      <geom name="socket_port_aft" fromto="0 0 -0.02 0 0 -0.0005"/>
      <site name="socket_port_aft_latch"/>
      <geom name="socket_port_aft_tag" class="tag" pos="0.052 0 -0.001" material="tag_2"/>
    </body>
    <!-- small_top: top of the small section -->
    <body name="socket_small_top" pos="-0.45 0 0.12" childclass="socket">
      <geom name="socket_small_top" fromto="0 0 -0.02 0 0 -0.0005"/>
      <site name="socket_small_top_latch"/>
      <geom name="socket_small_top_tag" class="tag" pos="0.052 0 -0.001" material="tag_3"/>
    </body>
    <!-- keel: underside of the large section -->
    <body name="socket_keel" pos="0.20 0 -0.175" euler="180 0 0" childclass="socket">
      <geom name="socket_keel" fromto="0 0 -0.02 0 0 -0.0005"/>
      <site name="socket_keel_latch"/>
      <geom name="socket_keel_tag" class="tag" pos="0.052 0 -0.001" material="tag_4"/>
    </body>
    <!-- stbd: -y side of the large section -->
    <body name="socket_stbd" pos="0.35 -0.175 0" euler="90 0 0" childclass="socket">
      <geom name="socket_stbd" fromto="0 0 -0.02 0 0 -0.0005"/>
      <site name="socket_stbd_latch"/>
      <geom name="socket_stbd_tag" class="tag" pos="0.052 0 -0.001" material="tag_5"/>
    </body>
    <!-- top_fwd: top of the large section, 0.40 m along from top_aft, near the node; turned
         180 deg about z so foot_right docks from home without a half turn of j7 -->
    <body name="socket_top_fwd" pos="0.45 0 0.175" euler="0 0 180" childclass="socket">
      <geom name="socket_top_fwd" fromto="0 0 -0.02 0 0 -0.0005"/>
      <site name="socket_top_fwd_latch"/>
      <geom name="socket_top_fwd_tag" class="tag" pos="0.052 0 -0.001" material="tag_6"/>
    </body>

    <!-- The arm. Its root (foot_left) floats: whichever weld is active holds it. In the straight
         configuration j1 ... j4 lie on foot_left's z axis and j4 ... j7 on a parallel line 45 mm
         to its +y side (the elbow offset, along j4's axis); foot_right is foot_left turned by
         180 deg about x. -->
    <body name="foot_left" pos="0.05 0 0.175" childclass="arm">
      <freejoint name="root"/>
      <site name="foot_left_latch" type="box" size="0.006 0.006 0.001" rgba="0.1 0.9 0.1 1"
            group="3"/>
      <geom name="foot_left_plate" class="foot" fromto="0 0 0 0 0 0.025"/>
      <camera name="foot_left_camera" pos="0.052 0 0.034" fovy="60"/>
      <body name="link1" pos="0 0 0.03">
        <joint name="j1" axis="0 0 1" range="-270 270"/>
        <geom name="j1_housing" class="housing" fromto="0 0 -0.005 0 0 0.026"/>
        <body name="link2" pos="0 0 0.05">
          <joint name="j2" axis="1 0 0" range="-120 120"/>
          <geom name="j2_housing" class="housing" fromto="-0.026 0 0 0.026 0 0"/>
          <geom name="shoulder_link" class="boom" size="0.018" fromto="0 0 0 0 0 0.06"/>
          <body name="link3" pos="0 0 0.06">
            <joint name="j3" axis="0 1 0" range="-150 150"/>
            <geom name="j3_housing" class="housing" fromto="0 -0.026 0 0 0.026 0"/>
            <geom name="upper_boom" class="boom" fromto="0 0 0.02 0 0 0.33"/>
            <body name="link4" pos="0 0 0.33">
              <joint name="j4" axis="0 1 0" range="-170 170"/>
              <geom name="j4_housing" class="housing" size="0.026" fromto="0 -0.022 0 0 0.067 0"/>
              <geom name="lower_boom" class="boom" fromto="0 0.045 0.02 0 0.045 0.31"/>
              <body name="link5" pos="0 0.045 0.33">
                <joint name="j5" axis="0 1 0" range="-150 150"/>
                <geom name="j5_housing" class="housing" fromto="0 -0.026 0 0 0.026 0"/>
                <geom name="wrist_link" class="boom" size="0.018" fromto="0 0 0 0 0 0.06"/>
                <body name="link6" pos="0 0 0.06">
                  <joint name="j6" axis="1 0 0" range="-120 120"/>
                  <geom name="j6_housing" class="housing" fromto="-0.026 0 0 0.026 0 0"/>
                  <body name="link7" pos="0 0 0.05">
                    <joint name="j7" axis="0 0 1" range="-270 270"/>
                    <geom name="j7_housing" class="housing" fromto="0 0 -0.026 0 0 0.005"/>
                    <body name="foot_right" pos="0 0 0.03" quat="0 1 0 0">
                      <site name="foot_right_latch" type="box" size="0.006 0.006 0.001"
                            rgba="0.1 0.9 0.1 1" group="3"/>
                      <geom name="foot_right_plate" class="foot" fromto="0 0 0 0 0 0.025"/>
                      <camera name="foot_right_camera" pos="0.052 0 0.034" fovy="60"/>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>

    <camera name="overview" mode="targetbody" target="view_target" pos="1.05 1.55 1.00"/>
    <camera name="side" mode="targetbody" target="view_target" pos="0.0 2.0 0.25"/>
    <camera name="top" pos="-0.05 0.1 2.2" xyaxes="1 0 0 0 1 0"/>
  </worldbody>

  <contact>
    <exclude body1="foot_left" body2="socket_top_aft"/>
    <exclude body1="foot_left" body2="socket_port_fwd"/>
    <exclude body1="foot_left" body2="socket_port_aft"/>
    <exclude body1="foot_left" body2="socket_small_top"/>
    <exclude body1="foot_left" body2="socket_keel"/>
    <exclude body1="foot_left" body2="socket_stbd"/>
    <exclude body1="foot_left" body2="socket_top_fwd"/>
    <exclude body1="foot_right" body2="socket_top_aft"/>
    <exclude body1="foot_right" body2="socket_port_fwd"/>
    <exclude body1="foot_right" body2="socket_port_aft"/>
    <exclude body1="foot_right" body2="socket_small_top"/>
    <exclude body1="foot_right" body2="socket_keel"/>
    <exclude body1="foot_right" body2="socket_stbd"/>
    <exclude body1="foot_right" body2="socket_top_fwd"/>
  </contact>

  <equality>
    <!-- Latches (electromagnets), the stationarm's weld class: solref ~2x timestep with a hard
         solimp keeps the held foot within a fraction of a millimetre. -->
    <weld name="weld_left_top_aft" body1="socket_top_aft" body2="foot_left"
          relpose="0 0 0 1 0 0 0" active="true" class="latch"/>
    <weld name="weld_left_port_fwd" body1="socket_port_fwd" body2="foot_left"
          relpose="0 0 0 1 0 0 0" active="false" class="latch"/>
    <weld name="weld_left_port_aft" body1="socket_port_aft" body2="foot_left"
          relpose="0 0 0 1 0 0 0" active="false" class="latch"/>
    <weld name="weld_left_small_top" body1="socket_small_top" body2="foot_left"
          relpose="0 0 0 1 0 0 0" active="false" class="latch"/>
    <weld name="weld_left_keel" body1="socket_keel" body2="foot_left"
          relpose="0 0 0 1 0 0 0" active="false" class="latch"/>
    <weld name="weld_left_stbd" body1="socket_stbd" body2="foot_left"
          relpose="0 0 0 1 0 0 0" active="false" class="latch"/>
    <weld name="weld_left_top_fwd" body1="socket_top_fwd" body2="foot_left"
          relpose="0 0 0 1 0 0 0" active="false" class="latch"/>
    <weld name="weld_right_top_aft" body1="socket_top_aft" body2="foot_right"
          relpose="0 0 0 1 0 0 0" active="false" class="latch"/>
    <weld name="weld_right_port_fwd" body1="socket_port_fwd" body2="foot_right"
          relpose="0 0 0 1 0 0 0" active="false" class="latch"/>
    <weld name="weld_right_port_aft" body1="socket_port_aft" body2="foot_right"
          relpose="0 0 0 1 0 0 0" active="false" class="latch"/>
    <weld name="weld_right_small_top" body1="socket_small_top" body2="foot_right"
          relpose="0 0 0 1 0 0 0" active="false" class="latch"/>
    <weld name="weld_right_keel" body1="socket_keel" body2="foot_right"
          relpose="0 0 0 1 0 0 0" active="false" class="latch"/>
    <weld name="weld_right_stbd" body1="socket_stbd" body2="foot_right"
          relpose="0 0 0 1 0 0 0" active="false" class="latch"/>
    <weld name="weld_right_top_fwd" body1="socket_top_fwd" body2="foot_right"
          relpose="0 0 0 1 0 0 0" active="false" class="latch"/>
  </equality>

  <actuator>
    <position name="j1" joint="j1" class="arm"/>
    <position name="j2" joint="j2" class="arm"/>
    <position name="j3" joint="j3" class="arm"/>
    <position name="j4" joint="j4" class="arm"/>
    <position name="j5" joint="j5" class="arm"/>
    <position name="j6" joint="j6" class="arm"/>
    <position name="j7" joint="j7" class="arm"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="0.05 0 0.175 1 0 0 0  0 0 0.5235988 1.7453293 0.8726646 0 0"
         ctrl="0 0 0.5235988 1.7453293 0.8726646 0 0"/>
  </keyframe>
</mujoco>
