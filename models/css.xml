<!--
  css: the Chinese Space Station (Tiangong) in its T shape at 1/20 scale, with the stationarm
  (the 7-DOF walking arm of models/stationarm.xml, unchanged) among the station's clutter.

  World frame: the node cabin's centre at the origin; Tianhe along -x behind it, Wentian along
  +y, Mengtian along -y (the lab modules on the node's two side ports, the T of the finished
  station); z is zenith. All sizes are the station's, divided by 20.

  Dimensions and their sources:
  - Tianhe: 16.6 m long, 4.2 m maximum diameter, in three parts: node cabin, small column,
    large column (CMSA, as reported by Xinhua and China Daily, April 2021). Small column and
    node 2.8 m in diameter (CAST's published figures of the core module). The split of the
    length, 2.8 m node + 4.6 m small column + 9.2 m large column, is estimated from CAST's
    published cutaway drawings, not an official figure.
  - Wentian and Mengtian: 17.9 m long, 4.2 m maximum diameter each (CMSA, Xinhua, July and
    October 2022); Wentian is a work cabin, an airlock cabin and a resource cabin (CAST via
    Xinhua). The split 8.0 m + 4.4 m + 5.5 m and the 2.8 m diameter of the airlock and resource
    cabins are estimated from published drawings; Mengtian is drawn with the same hull.
  - Solar wings: Tianhe carries two wings about 4.6 m wide (reported figures; here the roots
    and the first 6 m of each wing), Wentian's span more than 55 m tip to tip (Xinhua): here
    each lab module shows the roots of its two wings and the first 4 m of each.
  - Antennas, dishes, handrails and cameras: placed and sized to look like the published
    photographs, not measured.
  - The arm: the Tianhe arm is 10.2 m long with 7 joints; the stationarm spans 0.62 m (about
    1/16) with the same joint layout, so its reach against the hull is a little generous.

  Conventions (the same as models/stationarm.xml; see its header and ARCHITECTURE.md):
  - a socket is a body `socket_<name>` with a site `socket_<name>_latch` whose z axis is the
    socket axis (outward normal of the hull); t* on Tianhe, n* on the node, w* on Wentian,
    m* on Mengtian;
  - the feet are bodies `foot_a` / `foot_b` with sites `foot_a_latch` / `foot_b_latch`;
  - one weld `weld_<foot>_<socket>` per (foot, socket) pair, body1 = socket, body2 = foot;
    exactly one is active at start (foot a on t2);
  - one position actuator per joint, named after the joint; the `home` keyframe has foot a on
    t2.
  Station geoms are contype 1 / conaffinity 2, the arm's the reverse: the planner keeps its
  clearance margin to every station geom, clutter included.
-->
<mujoco model="css">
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
    <material name="metal" rgba="0.6 0.6 0.62 1" specular="0.5"/>
    <material name="gold" rgba="0.8 0.65 0.25 1" specular="0.6"/>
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
    <texture name="tag36h11_7" type="2d" file="tags/tag36h11_7.png"/>
    <material name="tag_7" texture="tag36h11_7" specular="0" shininess="0"/>
    <texture name="tag36h11_8" type="2d" file="tags/tag36h11_8.png"/>
    <material name="tag_8" texture="tag36h11_8" specular="0" shininess="0"/>
    <texture name="tag36h11_9" type="2d" file="tags/tag36h11_9.png"/>
    <material name="tag_9" texture="tag36h11_9" specular="0" shininess="0"/>
    <texture name="tag36h11_10" type="2d" file="tags/tag36h11_10.png"/>
    <material name="tag_10" texture="tag36h11_10" specular="0" shininess="0"/>
    <texture name="tag36h11_11" type="2d" file="tags/tag36h11_11.png"/>
    <material name="tag_11" texture="tag36h11_11" specular="0" shininess="0"/>
    <texture name="tag36h11_12" type="2d" file="tags/tag36h11_12.png"/>
    <material name="tag_12" texture="tag36h11_12" specular="0" shininess="0"/>
    <texture name="tag36h11_13" type="2d" file="tags/tag36h11_13.png"/>
    <material name="tag_13" texture="tag36h11_13" specular="0" shininess="0"/>
    <texture name="tag36h11_14" type="2d" file="tags/tag36h11_14.png"/>
    <material name="tag_14" texture="tag36h11_14" specular="0" shininess="0"/>
    <texture name="tag36h11_15" type="2d" file="tags/tag36h11_15.png"/>
    <material name="tag_15" texture="tag36h11_15" specular="0" shininess="0"/>
    <texture name="tag36h11_16" type="2d" file="tags/tag36h11_16.png"/>
    <material name="tag_16" texture="tag36h11_16" specular="0" shininess="0"/>
    <texture name="tag36h11_17" type="2d" file="tags/tag36h11_17.png"/>
    <material name="tag_17" texture="tag36h11_17" specular="0" shininess="0"/>
    <texture name="tag36h11_18" type="2d" file="tags/tag36h11_18.png"/>
    <material name="tag_18" texture="tag36h11_18" specular="0" shininess="0"/>
    <texture name="tag36h11_19" type="2d" file="tags/tag36h11_19.png"/>
    <material name="tag_19" texture="tag36h11_19" specular="0" shininess="0"/>
    <texture name="tag36h11_20" type="2d" file="tags/tag36h11_20.png"/>
    <material name="tag_20" texture="tag36h11_20" specular="0" shininess="0"/>
  </asset>

  <default>
    <default class="station">
      <geom contype="1" conaffinity="2" group="0"/>
      <default class="rail">
        <geom type="capsule" size="0.003" material="gold"/>
      </default>
      <default class="mast">
        <geom type="cylinder" size="0.004" material="metal"/>
      </default>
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

    <!-- The station, static in the world. -->
    <body name="station" childclass="station">
      <!-- Node cabin: a 2.8 m sphere with its docking ports (forward, nadir, and the two side
           ports the lab modules are berthed to). -->
      <geom name="node" type="sphere" size="0.07" material="hull_small"/>
      <geom name="node_port_fwd" type="cylinder" fromto="0.06 0 0 0.085 0 0" size="0.04"
            material="metal"/>
      <geom name="node_port_nadir" type="cylinder" fromto="0 0 -0.06 0 0 -0.085" size="0.04"
            material="metal"/>
      <!-- Tianhe core module, behind the node along -x. -->
      <geom name="tianhe_small" type="cylinder" fromto="-0.06 0 0 -0.30 0 0" size="0.07"
            material="hull_small"/>
      <geom name="tianhe_large" type="cylinder" fromto="-0.30 0 0 -0.76 0 0" size="0.105"
            material="hull"/>
      <geom name="tianhe_aft_port" type="cylinder" fromto="-0.76 0 0 -0.785 0 0" size="0.04"
            material="metal"/>
      <!-- Wentian (+y) and Mengtian (-y): berthing adapter, work cabin, airlock cabin, resource
           cabin. -->
      <geom name="wentian_adapter" type="cylinder" fromto="0 0.06 0 0 0.10 0" size="0.05"
            material="metal"/>
      <geom name="wentian_work" type="cylinder" fromto="0 0.10 0 0 0.50 0" size="0.105"
            material="hull"/>
      <geom name="wentian_airlock" type="cylinder" fromto="0 0.50 0 0 0.72 0" size="0.07"
            material="hull_small"/>
      <geom name="wentian_resource" type="cylinder" fromto="0 0.72 0 0 0.995 0" size="0.07"
            material="hull_small"/>
      <geom name="mengtian_adapter" type="cylinder" fromto="0 -0.06 0 0 -0.10 0" size="0.05"
            material="metal"/>
      <geom name="mengtian_work" type="cylinder" fromto="0 -0.10 0 0 -0.50 0" size="0.105"
            material="hull"/>
      <geom name="mengtian_airlock" type="cylinder" fromto="0 -0.50 0 0 -0.72 0" size="0.07"
            material="hull_small"/>
      <geom name="mengtian_resource" type="cylinder" fromto="0 -0.72 0 0 -0.995 0" size="0.07"
            material="hull_small"/>

      <!-- Solar wings: Tianhe's two roots at its aft end, each with its first 6 m of wing;
           each lab module's two roots on its resource cabin, each with its first 4 m. -->
      <geom name="tianhe_wing_root_port" class="mast" fromto="-0.73 0.10 0 -0.73 0.20 0"
            size="0.007"/>
      <geom name="tianhe_wing_port" type="box" pos="-0.73 0.35 0" size="0.115 0.15 0.002"
            material="panel"/>
      <geom name="tianhe_wing_root_stbd" class="mast" fromto="-0.73 -0.10 0 -0.73 -0.20 0"
            size="0.007"/>
      <geom name="tianhe_wing_stbd" type="box" pos="-0.73 -0.35 0" size="0.115 0.15 0.002"
            material="panel"/>
      <geom name="wentian_wing_root_fwd" class="mast" fromto="0.065 0.93 0 0.15 0.93 0"
            size="0.007"/>
      <geom name="wentian_wing_fwd" type="box" pos="0.25 0.93 0" size="0.10 0.05 0.002"
            material="panel"/>
      <geom name="wentian_wing_root_aft" class="mast" fromto="-0.065 0.93 0 -0.15 0.93 0"
            size="0.007"/>
      <geom name="wentian_wing_aft" type="box" pos="-0.25 0.93 0" size="0.10 0.05 0.002"
            material="panel"/>
      <geom name="mengtian_wing_root_fwd" class="mast" fromto="0.065 -0.93 0 0.15 -0.93 0"
            size="0.007"/>
      <geom name="mengtian_wing_fwd" type="box" pos="0.25 -0.93 0" size="0.10 0.05 0.002"
            material="panel"/>
      <geom name="mengtian_wing_root_aft" class="mast" fromto="-0.065 -0.93 0 -0.15 -0.93 0"
            size="0.007"/>
      <geom name="mengtian_wing_aft" type="box" pos="-0.25 -0.93 0" size="0.10 0.05 0.002"
            material="panel"/>
      <!-- Clutter on Tianhe: the relay dish, a whip antenna, handrails, an external camera. -->
      <geom name="tianhe_relay_dish_mast" class="mast" fromto="-0.62 0.07803 0.07026 -0.62 0.1226 0.1104" size="0.004"/>
      <geom name="tianhe_relay_dish" type="cylinder" pos="-0.62 0.1226 0.1104" zaxis="0 0.7431 0.6691" size="0.022 0.002" material="metal"/>
      <geom name="tianhe_whip" class="mast" fromto="-0.12 -0.0495 0.0495 -0.12 -0.1061 0.1061" size="0.004"/>
      <geom name="tianhe_rail_top_post0" class="rail" fromto="-0.7 -0.05564 0.08905 -0.7 -0.06889 0.1102"/>
      <geom name="tianhe_rail_top_post1" class="rail" fromto="-0.58 -0.05564 0.08905 -0.58 -0.06889 0.1102"/>
      <geom name="tianhe_rail_top_post2" class="rail" fromto="-0.46 -0.05564 0.08905 -0.46 -0.06889 0.1102"/>
      <geom name="tianhe_rail_top_post3" class="rail" fromto="-0.34 -0.05564 0.08905 -0.34 -0.06889 0.1102"/>
      <geom name="tianhe_rail_top_bar0" class="rail" fromto="-0.7 -0.06889 0.1102 -0.58 -0.06889 0.1102"/>
      <geom name="tianhe_rail_top_bar1" class="rail" fromto="-0.58 -0.06889 0.1102 -0.46 -0.06889 0.1102"/>
      <geom name="tianhe_rail_top_bar2" class="rail" fromto="-0.46 -0.06889 0.1102 -0.34 -0.06889 0.1102"/>
      <geom name="tianhe_rail_small_post0" class="rail" fromto="-0.28 0.04015 0.05734 -0.28 0.05162 0.07372"/>
      <geom name="tianhe_rail_small_post1" class="rail" fromto="-0.18 0.04015 0.05734 -0.18 0.05162 0.07372"/>
      <geom name="tianhe_rail_small_post2" class="rail" fromto="-0.08 0.04015 0.05734 -0.08 0.05162 0.07372"/>
      <geom name="tianhe_rail_small_bar0" class="rail" fromto="-0.28 0.05162 0.07372 -0.18 0.05162 0.07372"/>
      <geom name="tianhe_rail_small_bar1" class="rail" fromto="-0.18 0.05162 0.07372 -0.08 0.05162 0.07372"/>
      <geom name="tianhe_camera_post" class="mast" fromto="-0.36 0.08043 -0.06749 -0.36 0.1034 -0.08678" size="0.003"/>
      <geom name="tianhe_camera" type="box" pos="-0.36 0.1095 -0.09192" zaxis="0 0.766 -0.6428" size="0.008 0.008 0.008" material="joint"/>
      <!-- Clutter on Wentian: a handrail, a dish, an external camera, a payload platform. -->
      <geom name="wentian_rail_post0" class="rail" fromto="0.05564 0.14 0.08905 0.06889 0.14 0.1102"/>
      <geom name="wentian_rail_post1" class="rail" fromto="0.05564 0.26 0.08905 0.06889 0.26 0.1102"/>
      <geom name="wentian_rail_post2" class="rail" fromto="0.05564 0.38 0.08905 0.06889 0.38 0.1102"/>
      <geom name="wentian_rail_post3" class="rail" fromto="0.05564 0.48 0.08905 0.06889 0.48 0.1102"/>
      <geom name="wentian_rail_bar0" class="rail" fromto="0.06889 0.14 0.1102 0.06889 0.26 0.1102"/>
      <geom name="wentian_rail_bar1" class="rail" fromto="0.06889 0.26 0.1102 0.06889 0.38 0.1102"/>
      <geom name="wentian_rail_bar2" class="rail" fromto="0.06889 0.38 0.1102 0.06889 0.48 0.1102"/>
      <geom name="wentian_dish_mast" class="mast" fromto="-0.09093 0.42 0.0525 -0.1342 0.42 0.0775" size="0.004"/>
      <geom name="wentian_dish" type="cylinder" pos="-0.1342 0.42 0.0775" zaxis="-0.866 0 0.5" size="0.018 0.002" material="metal"/>
      <geom name="wentian_camera_post" class="mast" fromto="0.0495 0.66 0.0495 0.07071 0.66 0.07071" size="0.003"/>
      <geom name="wentian_camera" type="box" pos="0.07637 0.66 0.07637" zaxis="0.7071 0 0.7071" size="0.008 0.008 0.008" material="joint"/>
      <geom name="wentian_payload" type="box" pos="-0.085 0.84 0" zaxis="-1 0 0" size="0.02 0.04 0.015" material="metal"/>
      <!-- Clutter on Mengtian: a handrail, a payload platform, an antenna. -->
      <geom name="mengtian_rail_post0" class="rail" fromto="-0.05564 -0.14 0.08905 -0.06889 -0.14 0.1102"/>
      <geom name="mengtian_rail_post1" class="rail" fromto="-0.05564 -0.26 0.08905 -0.06889 -0.26 0.1102"/>
      <geom name="mengtian_rail_post2" class="rail" fromto="-0.05564 -0.38 0.08905 -0.06889 -0.38 0.1102"/>
      <geom name="mengtian_rail_post3" class="rail" fromto="-0.05564 -0.48 0.08905 -0.06889 -0.48 0.1102"/>
      <geom name="mengtian_rail_bar0" class="rail" fromto="-0.06889 -0.14 0.1102 -0.06889 -0.26 0.1102"/>
      <geom name="mengtian_rail_bar1" class="rail" fromto="-0.06889 -0.26 0.1102 -0.06889 -0.38 0.1102"/>
      <geom name="mengtian_rail_bar2" class="rail" fromto="-0.06889 -0.38 0.1102 -0.06889 -0.48 0.1102"/>
      <geom name="mengtian_payload" type="box" pos="0.125 -0.4 0" zaxis="1 0 0" size="0.02 0.03 0.02" material="metal"/>
      <geom name="mengtian_antenna" class="mast" fromto="0.0495 -0.62 0.0495 0.09899 -0.62 0.09899" size="0.004"/>
    </body>
    <body name="view_target" pos="-0.2 0 0"/>

    <!-- Base sockets: body frame = latch frame, z = socket axis (outward normal). -->
    <!-- t1: Tianhe large column, top, aft -->
    <body name="socket_t1" pos="-0.66 0 0.115" zaxis="0 0 1" childclass="socket">
      <geom name="socket_t1" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_t1_latch"/>
      <geom name="socket_t1_tag" class="tag" pos="0.039 0 -0.001" material="tag_0"/>
    </body>
    <!-- t2: Tianhe large column, top, forward -->
    <body name="socket_t2" pos="-0.42 0 0.115" zaxis="0 0 1" childclass="socket">
      <geom name="socket_t2" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_t2_latch"/>
      <geom name="socket_t2_tag" class="tag" pos="0.039 0 -0.001" material="tag_1"/>
    </body>
    <!-- t3: Tianhe large column, +y side -->
    <body name="socket_t3" pos="-0.54 0.115 0" zaxis="0 1 0" childclass="socket">
      <geom name="socket_t3" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_t3_latch"/>
      <geom name="socket_t3_tag" class="tag" pos="0.039 0 -0.001" material="tag_2"/>
    </body>
    <!-- t4: Tianhe large column, -y side -->
    <body name="socket_t4" pos="-0.54 -0.115 0" zaxis="0 -1 0" childclass="socket">
      <geom name="socket_t4" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_t4_latch"/>
      <geom name="socket_t4_tag" class="tag" pos="0.039 0 -0.001" material="tag_3"/>
    </body>
    <!-- t5: Tianhe large column, underside -->
    <body name="socket_t5" pos="-0.48 0 -0.115" zaxis="0 0 -1" childclass="socket">
      <geom name="socket_t5" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_t5_latch"/>
      <geom name="socket_t5_tag" class="tag" pos="0.039 0 -0.001" material="tag_4"/>
    </body>
    <!-- t6: Tianhe small column, top -->
    <body name="socket_t6" pos="-0.18 0 0.08" zaxis="0 0 1" childclass="socket">
      <geom name="socket_t6" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_t6_latch"/>
      <geom name="socket_t6_tag" class="tag" pos="0.039 0 -0.001" material="tag_5"/>
    </body>
    <!-- t7: Tianhe small column, +y side -->
    <body name="socket_t7" pos="-0.2 0.08 0" zaxis="0 1 0" childclass="socket">
      <geom name="socket_t7" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_t7_latch"/>
      <geom name="socket_t7_tag" class="tag" pos="0.039 0 -0.001" material="tag_6"/>
    </body>
    <!-- t8: Tianhe small column, -y side -->
    <body name="socket_t8" pos="-0.2 -0.08 0" zaxis="0 -1 0" childclass="socket">
      <geom name="socket_t8" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_t8_latch"/>
      <geom name="socket_t8_tag" class="tag" pos="0.039 0 -0.001" material="tag_7"/>
    </body>
    <!-- n1: node, top (zenith) -->
    <body name="socket_n1" pos="0 0 0.08" zaxis="0 0 1" childclass="socket">
      <geom name="socket_n1" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_n1_latch"/>
      <geom name="socket_n1_tag" class="tag" pos="0.039 0 -0.001" material="tag_8"/>
    </body>
    <!-- w1: Wentian work cabin, top, near the node -->
    <body name="socket_w1" pos="0 0.22 0.115" zaxis="0 0 1" childclass="socket">
      <geom name="socket_w1" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_w1_latch"/>
      <geom name="socket_w1_tag" class="tag" pos="0.039 0 -0.001" material="tag_9"/>
    </body>
    <!-- w2: Wentian work cabin, top, far end -->
    <body name="socket_w2" pos="0 0.46 0.115" zaxis="0 0 1" childclass="socket">
      <geom name="socket_w2" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_w2_latch"/>
      <geom name="socket_w2_tag" class="tag" pos="0.039 0 -0.001" material="tag_10"/>
    </body>
    <!-- w3: Wentian work cabin, forward (+x) side -->
    <body name="socket_w3" pos="0.115 0.34 0" zaxis="1 0 0" childclass="socket">
      <geom name="socket_w3" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_w3_latch"/>
      <geom name="socket_w3_tag" class="tag" pos="0.039 0 -0.001" material="tag_11"/>
    </body>
    <!-- w4: Wentian work cabin, aft (-x) side -->
    <body name="socket_w4" pos="-0.115 0.34 0" zaxis="-1 0 0" childclass="socket">
      <geom name="socket_w4" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_w4_latch"/>
      <geom name="socket_w4_tag" class="tag" pos="0.039 0 -0.001" material="tag_12"/>
    </body>
    <!-- w5: Wentian airlock cabin, top -->
    <body name="socket_w5" pos="0 0.62 0.08" zaxis="0 0 1" childclass="socket">
      <geom name="socket_w5" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_w5_latch"/>
      <geom name="socket_w5_tag" class="tag" pos="0.039 0 -0.001" material="tag_13"/>
    </body>
    <!-- w6: Wentian resource cabin, top -->
    <body name="socket_w6" pos="0 0.86 0.08" zaxis="0 0 1" childclass="socket">
      <geom name="socket_w6" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_w6_latch"/>
      <geom name="socket_w6_tag" class="tag" pos="0.039 0 -0.001" material="tag_14"/>
    </body>
    <!-- m1: Mengtian work cabin, top, near the node -->
    <body name="socket_m1" pos="0 -0.22 0.115" zaxis="0 0 1" childclass="socket">
      <geom name="socket_m1" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_m1_latch"/>
      <geom name="socket_m1_tag" class="tag" pos="0.039 0 -0.001" material="tag_15"/>
    </body>
    <!-- m2: Mengtian work cabin, top, far end -->
    <body name="socket_m2" pos="0 -0.46 0.115" zaxis="0 0 1" childclass="socket">
      <geom name="socket_m2" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_m2_latch"/>
      <geom name="socket_m2_tag" class="tag" pos="0.039 0 -0.001" material="tag_16"/>
    </body>
    <!-- m3: Mengtian work cabin, forward (+x) side -->
    <body name="socket_m3" pos="0.115 -0.34 0" zaxis="1 0 0" childclass="socket">
      <geom name="socket_m3" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_m3_latch"/>
      <geom name="socket_m3_tag" class="tag" pos="0.039 0 -0.001" material="tag_17"/>
    </body>
    <!-- m4: Mengtian work cabin, aft (-x) side -->
    <body name="socket_m4" pos="-0.115 -0.34 0" zaxis="-1 0 0" childclass="socket">
      <geom name="socket_m4" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_m4_latch"/>
      <geom name="socket_m4_tag" class="tag" pos="0.039 0 -0.001" material="tag_18"/>
    </body>
    <!-- m5: Mengtian airlock cabin, top -->
    <body name="socket_m5" pos="0 -0.62 0.08" zaxis="0 0 1" childclass="socket">
      <geom name="socket_m5" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_m5_latch"/>
      <geom name="socket_m5_tag" class="tag" pos="0.039 0 -0.001" material="tag_19"/>
    </body>
    <!-- m6: Mengtian resource cabin, top -->
    <body name="socket_m6" pos="0 -0.86 0.08" zaxis="0 0 1" childclass="socket">
      <geom name="socket_m6" fromto="0 0 -0.015 0 0 -0.0005"/>
      <site name="socket_m6_latch"/>
      <geom name="socket_m6_tag" class="tag" pos="0.039 0 -0.001" material="tag_20"/>
    </body>

    <!-- The arm. Its root (foot_a) floats: whichever weld is active holds it. In the straight
         configuration every joint lies on foot_a's z axis: roll z, yaw x, pitch y, elbow y,
         wrist pitch y, wrist yaw x, wrist roll z; foot_b is foot_a turned by 180 deg about x. -->
    <body name="foot_a" pos="-0.42 0 0.115" childclass="arm">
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


    <camera name="overview" mode="targetbody" target="view_target" pos="0.9 -1.3 1.1"/>
    <camera name="transfer" mode="targetbody" target="socket_n1" pos="0.45 -0.55 0.5"/>
    <camera name="top" pos="-0.1 0 2.4" xyaxes="1 0 0 0 1 0"/>
  </worldbody>

  <contact>
    <exclude body1="foot_a" body2="socket_t1"/>
    <exclude body1="foot_a" body2="socket_t2"/>
    <exclude body1="foot_a" body2="socket_t3"/>
    <exclude body1="foot_a" body2="socket_t4"/>
    <exclude body1="foot_a" body2="socket_t5"/>
    <exclude body1="foot_a" body2="socket_t6"/>
    <exclude body1="foot_a" body2="socket_t7"/>
    <exclude body1="foot_a" body2="socket_t8"/>
    <exclude body1="foot_a" body2="socket_n1"/>
    <exclude body1="foot_a" body2="socket_w1"/>
    <exclude body1="foot_a" body2="socket_w2"/>
    <exclude body1="foot_a" body2="socket_w3"/>
    <exclude body1="foot_a" body2="socket_w4"/>
    <exclude body1="foot_a" body2="socket_w5"/>
    <exclude body1="foot_a" body2="socket_w6"/>
    <exclude body1="foot_a" body2="socket_m1"/>
    <exclude body1="foot_a" body2="socket_m2"/>
    <exclude body1="foot_a" body2="socket_m3"/>
    <exclude body1="foot_a" body2="socket_m4"/>
    <exclude body1="foot_a" body2="socket_m5"/>
    <exclude body1="foot_a" body2="socket_m6"/>
    <exclude body1="foot_b" body2="socket_t1"/>
    <exclude body1="foot_b" body2="socket_t2"/>
    <exclude body1="foot_b" body2="socket_t3"/>
    <exclude body1="foot_b" body2="socket_t4"/>
    <exclude body1="foot_b" body2="socket_t5"/>
    <exclude body1="foot_b" body2="socket_t6"/>
    <exclude body1="foot_b" body2="socket_t7"/>
    <exclude body1="foot_b" body2="socket_t8"/>
    <exclude body1="foot_b" body2="socket_n1"/>
    <exclude body1="foot_b" body2="socket_w1"/>
    <exclude body1="foot_b" body2="socket_w2"/>
    <exclude body1="foot_b" body2="socket_w3"/>
    <exclude body1="foot_b" body2="socket_w4"/>
    <exclude body1="foot_b" body2="socket_w5"/>
    <exclude body1="foot_b" body2="socket_w6"/>
    <exclude body1="foot_b" body2="socket_m1"/>
    <exclude body1="foot_b" body2="socket_m2"/>
    <exclude body1="foot_b" body2="socket_m3"/>
    <exclude body1="foot_b" body2="socket_m4"/>
    <exclude body1="foot_b" body2="socket_m5"/>
    <exclude body1="foot_b" body2="socket_m6"/>
  </contact>

  <equality>
    <!-- Latches (electromagnets), as in models/stationarm.xml. -->
    <weld name="weld_a_t1" body1="socket_t1" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_a_t2" body1="socket_t2" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="true" class="latch"/>
    <weld name="weld_a_t3" body1="socket_t3" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_a_t4" body1="socket_t4" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_a_t5" body1="socket_t5" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_a_t6" body1="socket_t6" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_a_t7" body1="socket_t7" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_a_t8" body1="socket_t8" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_a_n1" body1="socket_n1" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_a_w1" body1="socket_w1" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_a_w2" body1="socket_w2" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_a_w3" body1="socket_w3" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_a_w4" body1="socket_w4" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_a_w5" body1="socket_w5" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_a_w6" body1="socket_w6" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_a_m1" body1="socket_m1" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_a_m2" body1="socket_m2" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_a_m3" body1="socket_m3" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_a_m4" body1="socket_m4" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_a_m5" body1="socket_m5" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_a_m6" body1="socket_m6" body2="foot_a" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_t1" body1="socket_t1" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_t2" body1="socket_t2" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_t3" body1="socket_t3" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_t4" body1="socket_t4" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_t5" body1="socket_t5" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_t6" body1="socket_t6" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_t7" body1="socket_t7" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_t8" body1="socket_t8" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_n1" body1="socket_n1" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_w1" body1="socket_w1" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_w2" body1="socket_w2" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_w3" body1="socket_w3" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_w4" body1="socket_w4" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_w5" body1="socket_w5" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_w6" body1="socket_w6" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_m1" body1="socket_m1" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_m2" body1="socket_m2" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_m3" body1="socket_m3" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_m4" body1="socket_m4" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_m5" body1="socket_m5" body2="foot_b" relpose="0 0 0 1 0 0 0"
          active="false" class="latch"/>
    <weld name="weld_b_m6" body1="socket_m6" body2="foot_b" relpose="0 0 0 1 0 0 0"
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
    <key name="home" qpos="-0.42 0 0.115 1 0 0 0  0 0 0.5235988 1.7453293 0.8726646 0 0"
         ctrl="0 0 0.5235988 1.7453293 0.8726646 0 0"/>
  </keyframe>
</mujoco>
