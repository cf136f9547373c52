<!--
  The stationarm's station alone: the 1/20-scale Tianhe-like module of `stationarm.xml` with its
  seven sockets s0 ... s6 (each with its AprilTag) and cameras, and no arm. It is what
  `walk model compose --station` takes: an arm composed onto it walks like the shipped model
  (`walk model compose --arm models/parts/stationarm_arm.xml --station models/parts/module_station.xml
  --feet foot_a,foot_b --start s0 -o stationarm_composed.xml`). Sockets follow the conventions
  of `stationarm.xml`: a body `socket_<name>` whose site `socket_<name>_latch` has the socket
  axis (outward normal) as its z.
-->
<mujoco model="module_station">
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

    <!-- AprilTags (tag36h11, `walk tag ID` writes them): one per socket, id in the name. -->
    <texture name="tag36h11_0" type="2d" file="../tags/tag36h11_0.png"/>
    <material name="tag_0" texture="tag36h11_0" specular="0" shininess="0"/>
    <texture name="tag36h11_1" type="2d" file="../tags/tag36h11_1.png"/>
    <material name="tag_1" texture="tag36h11_1" specular="0" shininess="0"/>
    <texture name="tag36h11_2" type="2d" file="../tags/tag36h11_2.png"/>
    <material name="tag_2" texture="tag36h11_2" specular="0" shininess="0"/>
    <texture name="tag36h11_3" type="2d" file="../tags/tag36h11_3.png"/>
    <material name="tag_3" texture="tag36h11_3" specular="0" shininess="0"/>
    <texture name="tag36h11_4" type="2d" file="../tags/tag36h11_4.png"/>
    <material name="tag_4" texture="tag36h11_4" specular="0" shininess="0"/>
    <texture name="tag36h11_5" type="2d" file="../tags/tag36h11_5.png"/>
    <material name="tag_5" texture="tag36h11_5" specular="0" shininess="0"/>
    <texture name="tag36h11_6" type="2d" file="../tags/tag36h11_6.png"/>
    <material name="tag_6" texture="tag36h11_6" specular="0" shininess="0"/>
  </asset>

  <default>
    <default class="station">
      <geom contype="1" conaffinity="2" group="0"/>
    </default>
    <default class="tag">
      <geom type="box" size="0.009 0.009 0.0005" contype="0" conaffinity="0" rgba="1 1 1 1"/>
    </default>
    <default class="socket">
      <geom type="cylinder" size="0.026" material="socket" contype="1" conaffinity="2"/>
      <site type="box" size="0.004 0.004 0.001" rgba="0.1 0.9 0.1 1" group="3"/>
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

    <camera name="overview" mode="targetbody" target="view_target" pos="0.55 0.80 0.50"/>
    <camera name="side" mode="targetbody" target="view_target" pos="0.09 1.05 0.12"/>
    <camera name="top" pos="0 0.05 1.3" xyaxes="1 0 0 0 1 0"/>
  </worldbody>

</mujoco>
