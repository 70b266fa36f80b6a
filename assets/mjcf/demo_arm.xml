<mujoco model="demo_arm">
  <compiler angle="radian" inertiafromgeom="false"/>

  <option timestep="0.001" gravity="0.0 -9.80665 0.0" integrator="RK4">
    <flag contact="disable"/>
  </option>

  <size nkey="1"/>

  <worldbody>
    <body name="thorax_link" pos="0.018 1.36 -0.024" quat="0.9973513752080986 0.016685957383311766 -0.07011992165458099 0.009747296233951248">
      <inertial pos="-0.05096751718724742 -0.19650015824870892 0.006" mass="16.8" fullinertia="0.2451122921234934 0.12788770787650658 0.221 0.005028838039772797 -0.003051845801287662 0.00483075948533591"/>
      <geom name="DEM_PEC/thorax_ellipsoid" size="0.110726 0.17" pos="-0.0364199 -0.171258 0.0221909" quat="-0.179111 0.700773 0.654268 0.22084" type="cylinder" contype="0" conaffinity="0" group="3" rgba="0.3 0.5 0.9 0.3"/>
      <site name="thorax_link" pos="-0.0041197980016766615 -0.011959400671663319 0.002" quat="0.9999875000260416 0.0 0.0 -0.004999979166692708"/>
      <site name="DEM_PEC/DEM_PEC-P1" pos="0.07967597203363988 -0.13280338655506732 0.017" group="4" quat="1.0 0.0 0.0 0.0"/>
      <body name="shoulder_link" pos="-0.02519874667709996 -0.019749004174979143 0.17" quat="0.997751383380491 -0.0011992001791792776 0.05995201407790342 -0.02994152449775769">
        <inertial pos="-0.032 -0.021 -0.018" mass="0.52" fullinertia="0.00061 0.00052 0.00043 4.5e-05 -3.8e-05 2.9e-05"/>
        <joint name="girdle_r1" axis="0.10992856988873677 0.9593766090289753 -0.25983115973701415" limited="false"/>
        <joint name="girdle_r2" axis="-0.9022584746700504 0.35087829181613067 -0.25062735129723623" limited="false"/>
        <site name="shoulder_link" pos="0.0 0.0 0.0" quat="1.0 0.0 0.0 0.0"/>
        <site name="DEM_BIC/DEM_BIC-P1" pos="0.015 -0.025 0.005" group="4" quat="1.0 0.0 0.0 0.0"/>
        <site name="DEM_DELT/DEM_DELT-P1" pos="-0.005 -0.01 0.022" group="4" quat="1.0 0.0 0.0 0.0"/>
        <body name="upper_arm" pos="-0.012 -0.04649527535436437 0.008685047247873796" quat="0.998088244480025 0.014972446617541053 0.059957260655201294 0.0008994263678174819">
          <inertial pos="0.0046 -0.152 -0.0072" mass="1.93" fullinertia="0.01318 0.00224 0.01262 -0.00041 0.00019 0.00063"/>
          <joint name="shoulder_elv" axis="-0.7717483893031464 0.040017509751982275 0.634667647293644" limited="false"/>
          <geom name="DEM_TRI/elbow_cylinder" size="0.015 0.05" pos="0.0058 -0.2915 -0.0124" quat="0.995838 0.0314842 -0.0851881 0.00769784" type="cylinder" contype="0" conaffinity="0" group="3" rgba="0.3 0.5 0.9 0.3"/>
          <geom name="DEM_DELT/humeral_head" size="0.03" contype="0" conaffinity="0" group="3" rgba="0.3 0.5 0.9 0.3"/>
          <site name="upper_arm" pos="0.0 0.0 0.0" quat="1.0 0.0 0.0 0.0"/>
          <site name="DEM_BIC/DEM_BIC-P2" pos="0.022 -0.05 0.004" group="4" quat="1.0 0.0 0.0 0.0"/>
          <site name="DEM_BIC/DEM_BIC-P3" pos="0.022 -0.2 -0.006" group="4" quat="1.0 0.0 0.0 0.0"/>
          <site name="DEM_TRI/DEM_TRI-P1" pos="-0.022 -0.13 -0.008" group="4" quat="1.0 0.0 0.0 0.0"/>
          <site name="DEM_DELT/DEM_DELT-P2" pos="0.004 -0.12 0.012" group="4" quat="1.0 0.0 0.0 0.0"/>
          <site name="DEM_PEC/DEM_PEC-P2" pos="0.015 -0.07 0.005" group="4" quat="1.0 0.0 0.0 0.0"/>
          <site name="DEM_BRA/DEM_BRA-P1" pos="0.012 -0.17 -0.004" group="4" quat="1.0 0.0 0.0 0.0"/>
          <site name="DEM_TRI/elbow_cylinder/side" pos="-0.023761023603647083 -0.2917990227563747 -0.017504553741101193" group="4" quat="1.0 0.0 0.0 0.0"/>
          <body name="forearm" pos="0.0058 -0.2915 -0.0124" quat="0.9958375717528858 0.03148424070495041 -0.0851881245652681 0.007697837722439516">
            <inertial pos="0.011189117005046835 -0.13083408404267718 0.015347511634172306" mass="1.27" fullinertia="0.007082439189698448 0.0012405826053063364 0.006526978204995214 0.00047007566075188417 -0.00018540960442178404 0.0006976280307821773"/>
            <joint name="elbow_flexion" limited="false" axis="0.0 0.0 1.0"/>
            <geom name="DEM_ECR/wrist_torus" size="0.0145552" pos="-0.00164937 -0.259715 0.0250136" quat="0.720549 0.691917 0.0365909 -0.0268438" contype="0" conaffinity="0" group="3" rgba="0.3 0.5 0.9 0.3"/>
            <site name="forearm" pos="-0.0012602299974899932 -0.013673263503691944 -0.00354311804940681" quat="0.9987645040601705 -0.020247915134649665 0.04485513800292507 0.006892311432337934"/>
            <site name="DEM_TRI/DEM_TRI-P2" pos="-0.022092778996821973 -0.0018120248105235274 0.0008518698748219544" group="4" quat="1.0 0.0 0.0 0.0"/>
            <site name="DEM_BRA/DEM_BRA-P3" pos="0.008259540701672619 -0.04349719015957039 -0.0021620443148987843" group="4" quat="1.0 0.0 0.0 0.0"/>
            <site name="DEM_ECR/DEM_ECR-P1" pos="-0.009489671874754331 -0.18316836405908052 0.016247970200294254" group="4" quat="1.0 0.0 0.0 0.0"/>
            <site name="DEM_ECR/wrist_torus/side" pos="-0.0016493723523833452 -0.2597145161121988 0.025013605532035584" group="4" quat="1.0 0.0 0.0 0.0"/>
            <body name="hand" pos="0.01839771131889687 -0.2593098452656388 0.023619448904176277" quat="0.9985763847073198 -0.021473620200739542 0.044281430736097714 -0.020572856687814292">
              <inertial pos="0.0038 -0.068 0.0024" mass="0.46" fullinertia="0.00094 0.00027 0.00081 4.2e-05 1.5e-05 -6.6e-05"/>
              <joint name="wrist_dev" axis="0.9016243864569252 -0.100180489606325 -0.42075804834656505" limited="false"/>
              <joint name="wrist_r3" axis="0.2800330507721922 0.060007080165469746 0.9581130626420004" limited="false"/>
              <joint name="wrist_flex" axis="-0.12001055953523733 -0.2200193591479351 0.9680851962509144" limited="false"/>
              <site name="hand" pos="0.0 0.0 0.0" quat="1.0 0.0 0.0 0.0"/>
              <site name="DEM_ECR/DEM_ECR-P2" pos="-0.01 -0.06 0.004" group="4" quat="1.0 0.0 0.0 0.0"/>
            </body>
            <body name="DEM_BIC/DEM_BIC-P4" pos="0.011340688005945971 -0.04945584693738876 -0.002192715042445768" quat="0.9987645040601705 -0.020247915134649665 0.04485513800292507 0.006892311432337934">
              <inertial pos="0.0 0.0 0.0" mass="1e-12" diaginertia="1e-14 1e-14 1e-14" quat="1.0 0.0 0.0 0.0"/>
              <joint name="DEM_BIC/DEM_BIC-P4/x" type="slide" armature="0.001" axis="1.0 0.0 0.0" limited="false"/>
              <joint name="DEM_BIC/DEM_BIC-P4/y" type="slide" armature="0.001" axis="0.0 1.0 0.0" limited="false"/>
              <joint name="DEM_BIC/DEM_BIC-P4/z" type="slide" armature="0.001" limited="false" axis="0.0 0.0 1.0"/>
              <site name="DEM_BIC/DEM_BIC-P4" group="4" pos="0.0 0.0 0.0" quat="1.0 0.0 0.0 0.0"/>
            </body>
          </body>
          <body name="DEM_BRA/DEM_BRA-P2" pos="0.02814371556032958 -0.2557634889142509 -0.010053893335123593" quat="1.0 0.0 0.0 0.0">
            <inertial pos="0.0 0.0 0.0" mass="1e-12" diaginertia="1e-14 1e-14 1e-14" quat="1.0 0.0 0.0 0.0"/>
            <joint name="DEM_BRA/DEM_BRA-P2/x" type="slide" armature="0.001" axis="1.0 0.0 0.0" limited="false"/>
            <joint name="DEM_BRA/DEM_BRA-P2/y" type="slide" armature="0.001" axis="0.0 1.0 0.0" limited="false"/>
            <joint name="DEM_BRA/DEM_BRA-P2/z" type="slide" armature="0.001" limited="false" axis="0.0 0.0 1.0"/>
            <site name="DEM_BRA/DEM_BRA-P2" group="4" pos="0.0 0.0 0.0" quat="1.0 0.0 0.0 0.0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <tendon>
    <spatial name="DEM_BIC" springlength="0.363062">
      <site site="DEM_BIC/DEM_BIC-P1"/>
      <site site="DEM_BIC/DEM_BIC-P2"/>
      <site site="DEM_BIC/DEM_BIC-P3"/>
      <site site="DEM_BIC/DEM_BIC-P4"/>
    </spatial>
    <spatial name="DEM_TRI" springlength="0.163859">
      <site site="DEM_TRI/DEM_TRI-P1"/>
      <geom geom="DEM_TRI/elbow_cylinder" sidesite="DEM_TRI/elbow_cylinder/side"/>
      <site site="DEM_TRI/DEM_TRI-P2"/>
    </spatial>
    <spatial name="DEM_DELT" springlength="0.161885">
      <site site="DEM_DELT/DEM_DELT-P1"/>
      <geom geom="DEM_DELT/humeral_head"/>
      <site site="DEM_DELT/DEM_DELT-P2"/>
    </spatial>
    <spatial name="DEM_PEC" springlength="0.197148">
      <site site="DEM_PEC/DEM_PEC-P1"/>
      <geom geom="DEM_PEC/thorax_ellipsoid"/>
      <site site="DEM_PEC/DEM_PEC-P2"/>
    </spatial>
    <spatial name="DEM_BRA" springlength="0.16766">
      <site site="DEM_BRA/DEM_BRA-P1"/>
      <site site="DEM_BRA/DEM_BRA-P2"/>
      <site site="DEM_BRA/DEM_BRA-P3"/>
    </spatial>
    <spatial name="DEM_ECR" springlength="0.137189">
      <site site="DEM_ECR/DEM_ECR-P1"/>
      <geom geom="DEM_ECR/wrist_torus" sidesite="DEM_ECR/wrist_torus/side"/>
      <site site="DEM_ECR/DEM_ECR-P2"/>
    </spatial>
  </tendon>

  <equality>
    <joint name="couple:girdle_r1" joint1="girdle_r1" joint2="shoulder_elv" polycoef="0.0 -0.16153846153846158 0.0 0.0 0.0" solref="0.001" solimp="0.9999 0.9999"/>
    <joint name="couple:girdle_r2" joint1="girdle_r2" joint2="shoulder_elv" polycoef="0.019999999999999907 0.12000000000000004 0.0 0.0 0.0" solref="0.001" solimp="0.9999 0.9999"/>
    <joint name="couple:wrist_r3" joint1="wrist_r3" joint2="wrist_flex" solref="0.001" solimp="0.9999 0.9999" polycoef="0.0 1.0 0.0 0.0 0.0"/>
    <joint name="couple:DEM_BIC/DEM_BIC-P4/x" joint1="DEM_BIC/DEM_BIC-P4/x" joint2="elbow_flexion" polycoef="0.0 0.003000000000000001 -0.0006000000000000022 2.00000000000009e-05 0.0" solref="0.001" solimp="0.9999 0.9999"/>
    <joint name="couple:DEM_BIC/DEM_BIC-P4/y" joint1="DEM_BIC/DEM_BIC-P4/y" joint2="elbow_flexion" polycoef="0.0 0.0010000000000000013 0.0004 0.0 0.0" solref="0.001" solimp="0.9999 0.9999"/>
    <joint name="couple:DEM_BIC/DEM_BIC-P4/z" joint1="DEM_BIC/DEM_BIC-P4/z" joint2="elbow_flexion" polycoef="0.0 0.0016000000000000007 0.0 0.0 0.0" solref="0.001" solimp="0.9999 0.9999"/>
    <joint name="couple:DEM_BRA/DEM_BRA-P2/x" joint1="DEM_BRA/DEM_BRA-P2/x" joint2="elbow_flexion" polycoef="0.0 0.0006746443171751016 -0.006313990061377539 4.88902744675934e-05 0.0006477712093575759" solref="0.001" solimp="0.9999 0.9999"/>
    <joint name="couple:DEM_BRA/DEM_BRA-P2/y" joint1="DEM_BRA/DEM_BRA-P2/y" joint2="elbow_flexion" polycoef="0.0 -0.003584047934992663 0.03354307220106801 -0.00025972958310897364 -0.0034412845497121475" solref="0.001" solimp="0.9999 0.9999"/>
    <joint name="couple:DEM_BRA/DEM_BRA-P2/z" joint1="DEM_BRA/DEM_BRA-P2/z" joint2="elbow_flexion" polycoef="0.0 -0.00025299161894066363 0.002367746273016576 -1.8333852925346713e-05 -0.0002429142035090911" solref="0.001" solimp="0.9999 0.9999"/>
  </equality>

  <custom>
    <numeric name="coordinate:girdle_r1" size="7" data="1.0 0.0 0.0 -6.2832 6.2832 0.0 1.0"/>
    <numeric name="coordinate:girdle_r2" size="7" data="1.0 0.0 0.0 -6.2832 6.2832 0.0 1.0"/>
    <numeric name="coordinate:shoulder_elv" size="7" data="1.0 0.0 0.0 0.0 2.6 0.5 0.0"/>
    <numeric name="coordinate:elbow_flexion" size="7" data="1.0 0.0 0.0 0.0 2.5 0.0 0.0"/>
    <numeric name="coordinate:wrist_dev" size="7" data="1.0000000000000004 -9.071893555532188e-19 2.0 -0.2 0.4 0.0 0.0"/>
    <numeric name="coordinate:wrist_r3" size="7" data="1.0 0.0 0.0 -6.2832 6.2832 0.0 1.0"/>
    <numeric name="coordinate:wrist_flex" size="7" data="0.5000000000000001 1.7625756872407845e-18 2.0 -1.2 1.2 0.0 0.0"/>
    <numeric name="restraint:shoulder_elv_ligaments" size="6" data="2.443460952792061 0.17453292519943295 171.88733853924697 171.88733853924697 0.0 0.13962634015954636"/>
    <numeric name="restraint:shoulder_elv_damping" size="6" data="3.490658503988659 3.490658503988659 5.729577951308232e-07 5.729577951308232e-07 0.12605071492878112 0.017453292519943295"/>
    <numeric name="restraint:elbow_flexion_ligaments" size="6" data="2.356194490192345 0.2617993877991494 68.75493541569878 68.75493541569878 0.6875493541569879 0.10471975511965978"/>
    <numeric name="restraint:elbow_flexion_damping" size="6" data="3.490658503988659 3.490658503988659 5.729577951308232e-07 5.729577951308232e-07 0.10313240312354818 0.017453292519943295"/>
    <numeric name="restraint:wrist_dev_ligaments" size="6" data="0.35 -0.15 80.0 80.0 0.0 0.06"/>
    <numeric name="restraint:wrist_dev_damping" size="6" data="3.6 3.6 6e-07 6e-07 0.08 0.02"/>
    <numeric name="restraint:wrist_flex_ligaments" size="6" data="1.05 -1.05 28.0 22.0 0.0 0.1"/>
    <numeric name="restraint:wrist_flex_damping" size="6" data="3.6 3.6 6e-07 6e-07 0.03 0.02"/>
    <text name="restraint:shoulder_elv_ligaments" data="shoulder_elv"/>
    <text name="restraint:shoulder_elv_damping" data="shoulder_elv"/>
    <text name="restraint:elbow_flexion_ligaments" data="elbow_flexion"/>
    <text name="restraint:elbow_flexion_damping" data="elbow_flexion"/>
    <text name="restraint:wrist_dev_ligaments" data="wrist_dev"/>
    <text name="restraint:wrist_dev_damping" data="wrist_dev"/>
    <text name="restraint:wrist_flex_ligaments" data="wrist_flex"/>
    <text name="restraint:wrist_flex_damping" data="wrist_flex"/>
  </custom>

  <keyframe>
    <key name="default" qpos="-0.08076923076923076 0.08 0.5 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0"/>
  </keyframe>
</mujoco>
