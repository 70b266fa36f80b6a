<mujoco model="demo_arm_muscles">
  <compiler angle="radian" inertiafromgeom="false"/>

  <option timestep="0.001" gravity="0.0 -9.80665 0.0" integrator="RK4">
    <flag contact="disable"/>
  </option>

  <size nkey="1"/>

  <worldbody>
    <body name="thorax_link" pos="0.018 1.36 -0.024" quat="0.9973513752080986 0.016685957383311766 -0.07011992165458099 0.009747296233951248">
      <inertial pos="-0.05096751718724742 -0.19650015824870892 0.006" mass="16.8" fullinertia="0.2451122921234934 0.12788770787650658 0.221 0.005028838039772797 -0.003051845801287662 0.00483075948533591"/>
      <geom name="visual:thorax_link:capsule:0" size="0.00677985 0.0847482" pos="-0.0146593 -0.0158542 0.086" quat="0.0664379 -0.345867 0.935928 0" type="capsule" contype="0" conaffinity="0" group="2" rgba="0.75 0.72 0.66 1"/>
      <geom name="DEM_PEC/thorax_ellipsoid" size="0.110726 0.17" pos="-0.0364196 -0.171258 0.0221907" quat="-0.179109 0.700774 0.654268 0.220839" type="cylinder" contype="0" conaffinity="0" group="3" rgba="0.3 0.5 0.9 0.3"/>
      <site name="thorax_link" pos="-0.0041197980016766615 -0.011959400671663319 0.002" quat="0.9999875000260416 0.0 0.0 -0.004999979166692708"/>
      <site name="DEM_PEC/DEM_PEC-P1" pos="0.07967597203363988 -0.13280338655506732 0.017" group="4" quat="1.0 0.0 0.0 0.0"/>
      <body name="shoulder_link" pos="-0.02519874667709996 -0.019749004174979143 0.17" quat="0.997751383380491 -0.0011992001791792776 0.05995201407790342 -0.02994152449775769">
        <inertial pos="-0.032 -0.021 -0.018" mass="0.52" fullinertia="0.00061 0.00052 0.00043 4.5e-05 -3.8e-05 2.9e-05"/>
        <joint name="girdle_r1" axis="0.10992856988873677 0.9593766090289753 -0.25983115973701415" limited="false"/>
        <joint name="girdle_r2" axis="-0.9022584746700504 0.35087829181613067 -0.25062735129723623" limited="false"/>
        <geom name="visual:shoulder_link:capsule:0" size="0.004 0.024399" pos="-0.006 -0.0232476 0.00434252" quat="0.641101 -0.743106 0.191789 0" type="capsule" contype="0" conaffinity="0" group="2" rgba="0.75 0.72 0.66 1"/>
        <site name="shoulder_link" pos="0.0 0.0 0.0" quat="1.0 0.0 0.0 0.0"/>
        <site name="DEM_BIC/DEM_BIC-P1" pos="0.015 -0.025 0.005" group="4" quat="1.0 0.0 0.0 0.0"/>
        <site name="DEM_DELT/DEM_DELT-P1" pos="-0.005 -0.01 0.022" group="4" quat="1.0 0.0 0.0 0.0"/>
        <body name="upper_arm" pos="-0.012 -0.04649527535436437 0.008685047247873796" quat="0.998088244480025 0.014972446617541053 0.059957260655201294 0.0008994263678174819">
          <inertial pos="0.0046 -0.152 -0.0072" mass="1.93" fullinertia="0.01318 0.00224 0.01262 -0.00041 0.00019 0.00063"/>
          <joint name="shoulder_elv" axis="-0.7717483893031464 0.040017509751982275 0.6346676472936441" limited="false"/>
          <geom name="visual:upper_arm:capsule:0" size="0.0116729 0.145911" pos="0.0029 -0.14575 -0.0062" quat="0.721974 -0.691784 -0.0137645 0" type="capsule" contype="0" conaffinity="0" group="2" rgba="0.75 0.72 0.66 1"/>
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
            <geom name="visual:forearm:capsule:0" size="0.00991658 0.123957" pos="0.00856874 -0.136492 0.0100382" quat="0.667246 -0.742463 -0.0594183 0" type="capsule" contype="0" conaffinity="0" group="2" rgba="0.75 0.72 0.66 1"/>
            <geom name="DEM_ECR/wrist_torus" size="0.0145552" pos="-0.00164937 -0.259715 0.0250136" quat="0.720549 0.691917 0.0365909 -0.0268438" contype="0" conaffinity="0" group="3" rgba="0.3 0.5 0.9 0.3"/>
            <site name="forearm" pos="-0.0012602299974899932 -0.013673263503691944 -0.00354311804940681" quat="0.9987645040601705 -0.020247915134649665 0.04485513800292507 0.006892311432337932"/>
            <site name="DEM_TRI/DEM_TRI-P2" pos="-0.022092778996821973 -0.0018120248105235274 0.0008518698748219544" group="4" quat="1.0 0.0 0.0 0.0"/>
            <site name="DEM_BRA/DEM_BRA-P3" pos="0.008259540701672619 -0.04349719015957039 -0.0021620443148987843" group="4" quat="1.0 0.0 0.0 0.0"/>
            <site name="DEM_ECR/DEM_ECR-P1" pos="-0.009489671874754331 -0.18316836405908052 0.016247970200294254" group="4" quat="1.0 0.0 0.0 0.0"/>
            <site name="DEM_ECR/wrist_torus/side" pos="-0.001649372352510571 -0.25971451611203583 0.025013605531799717" group="4" quat="1.0 0.0 0.0 0.0"/>
            <body name="hand" pos="0.01839771131889687 -0.2593098452656388 0.023619448904176277" quat="0.9985763847073198 -0.021473620200739542 0.044281430736097714 -0.020572856687814292">
              <inertial pos="0.0038 -0.068 0.0024" mass="0.46" fullinertia="0.00094 0.00027 0.00081 4.2e-05 1.5e-05 -6.6e-05"/>
              <joint name="wrist_dev" axis="0.9016243864569252 -0.100180489606325 -0.42075804834656505" limited="false"/>
              <joint name="wrist_r3" axis="0.2800330507721922 0.060007080165469746 0.9581130626420004" limited="false"/>
              <joint name="wrist_flex" axis="-0.12001055953523733 -0.2200193591479351 0.9680851962509144" limited="false"/>
              <geom name="visual:hand:capsule:0" size="0.00545187 0.0681484" pos="0.0038 -0.068 0.0024" quat="0.694544 -0.718329 -0.0401419 0" type="capsule" contype="0" conaffinity="0" group="2" rgba="0.75 0.72 0.66 1"/>
              <site name="hand" pos="0.0 0.0 0.0" quat="1.0 0.0 0.0 0.0"/>
              <site name="DEM_ECR/DEM_ECR-P2" pos="-0.01 -0.06 0.004" group="4" quat="1.0 0.0 0.0 0.0"/>
            </body>
            <body name="DEM_BIC/DEM_BIC-P4" pos="0.011340688005945971 -0.04945584693738876 -0.002192715042445768" quat="0.9987645040601705 -0.020247915134649665 0.04485513800292507 0.006892311432337932">
              <inertial pos="0.0 0.0 0.0" mass="1e-12" diaginertia="1e-14 1e-14 1e-14" quat="1.0 0.0 0.0 0.0"/>
              <joint name="DEM_BIC/DEM_BIC-P4/x" type="slide" armature="0.001" axis="1.0 0.0 0.0" limited="false"/>
              <joint name="DEM_BIC/DEM_BIC-P4/y" type="slide" armature="0.001" axis="0.0 1.0 0.0" limited="false"/>
              <joint name="DEM_BIC/DEM_BIC-P4/z" type="slide" armature="0.001" limited="false" axis="0.0 0.0 1.0"/>
              <site name="DEM_BIC/DEM_BIC-P4" group="4" pos="0.0 0.0 0.0" quat="1.0 0.0 0.0 0.0"/>
            </body>
          </body>
          <body name="DEM_BRA/DEM_BRA-P2" pos="0.028143715560359956 -0.25576348891441225 -0.010053893335134984" quat="1.0 0.0 0.0 0.0">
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
    <joint name="couple:DEM_BIC/DEM_BIC-P4/x" joint1="DEM_BIC/DEM_BIC-P4/x" joint2="elbow_flexion" polycoef="0.0 0.0030000000000000014 -0.0006000000000000022 2.0000000000001137e-05 0.0" solref="0.001" solimp="0.9999 0.9999"/>
    <joint name="couple:DEM_BIC/DEM_BIC-P4/y" joint1="DEM_BIC/DEM_BIC-P4/y" joint2="elbow_flexion" polycoef="0.0 0.0010000000000000013 0.00039999999999999996 0.0 0.0" solref="0.001" solimp="0.9999 0.9999"/>
    <joint name="couple:DEM_BIC/DEM_BIC-P4/z" joint1="DEM_BIC/DEM_BIC-P4/z" joint2="elbow_flexion" polycoef="0.0 0.0016000000000000007 0.0 0.0 0.0" solref="0.001" solimp="0.9999 0.9999"/>
    <joint name="couple:DEM_BRA/DEM_BRA-P2/x" joint1="DEM_BRA/DEM_BRA-P2/x" joint2="elbow_flexion" polycoef="0.0 0.0006746443172798251 -0.006313990061537544 4.889027415000413e-05 0.0006477712095678779" solref="0.001" solimp="0.9999 0.9999"/>
    <joint name="couple:DEM_BRA/DEM_BRA-P2/y" joint1="DEM_BRA/DEM_BRA-P2/y" joint2="elbow_flexion" polycoef="0.0 -0.003584047935549027 0.033543072201918135 -0.00025972958142184924 -0.0034412845508293615" solref="0.001" solimp="0.9999 0.9999"/>
    <joint name="couple:DEM_BRA/DEM_BRA-P2/z" joint1="DEM_BRA/DEM_BRA-P2/z" joint2="elbow_flexion" polycoef="0.0 -0.00025299161897992866 0.002367746273076568 -1.8333852806243147e-05 -0.00024291420358795606" solref="0.001" solimp="0.9999 0.9999"/>
  </equality>

  <actuator>
    <general name="DEM_BIC" tendon="DEM_BIC" ctrlrange="0.01 1" ctrllimited="true" actlimited="false" dyntype="user" actdim="2" gaintype="user" biastype="user"/>
    <general name="DEM_TRI" tendon="DEM_TRI" ctrlrange="0.01 1" ctrllimited="true" actlimited="false" dyntype="user" actdim="2" gaintype="user" biastype="user"/>
    <general name="DEM_DELT" tendon="DEM_DELT" ctrlrange="0.01 1" ctrllimited="true" actlimited="false" dyntype="user" actdim="2" gaintype="user" biastype="user"/>
    <general name="DEM_PEC" tendon="DEM_PEC" ctrlrange="0.01 1" ctrllimited="true" actlimited="false" dyntype="user" actdim="2" gaintype="user" biastype="user"/>
    <general name="DEM_BRA" tendon="DEM_BRA" ctrlrange="0.01 1" ctrllimited="true" actlimited="false" dyntype="user" actdim="2" gaintype="user" biastype="user"/>
    <general name="DEM_ECR" tendon="DEM_ECR" ctrlrange="0.01 1" ctrllimited="true" actlimited="false" dyntype="user" actdim="2" gaintype="user" biastype="user"/>
  </actuator>

  <custom>
    <numeric name="coordinate:girdle_r1" size="7" data="1.0 0.0 0.0 -6.2832 6.2832 0.0 1.0"/>
    <numeric name="coordinate:girdle_r2" size="7" data="1.0 0.0 0.0 -6.2832 6.2832 0.0 1.0"/>
    <numeric name="coordinate:shoulder_elv" size="7" data="1.0 0.0 0.0 0.0 2.6 0.5 0.0"/>
    <numeric name="coordinate:elbow_flexion" size="7" data="1.0 0.0 0.0 0.0 2.5 0.0 0.0"/>
    <numeric name="coordinate:wrist_dev" size="7" data="1.0000000000000004 -9.071893555532188e-19 2.0 -0.2 0.4 0.0 0.0"/>
    <numeric name="coordinate:wrist_r3" size="7" data="1.0 0.0 0.0 -6.2832 6.2832 0.0 1.0"/>
    <numeric name="coordinate:wrist_flex" size="7" data="0.5000000000000001 1.8744821066594508e-18 2.0 -1.2 1.2 0.0 0.0"/>
    <numeric name="restraint:shoulder_elv_ligaments" size="6" data="2.443460952792061 0.17453292519943295 171.88733853924697 171.88733853924697 0.0 0.13962634015954636"/>
    <numeric name="restraint:shoulder_elv_damping" size="6" data="3.490658503988659 3.490658503988659 5.729577951308232e-07 5.729577951308232e-07 0.12605071492878112 0.017453292519943295"/>
    <numeric name="restraint:elbow_flexion_ligaments" size="6" data="2.356194490192345 0.2617993877991494 68.75493541569878 68.75493541569878 0.6875493541569879 0.10471975511965978"/>
    <numeric name="restraint:elbow_flexion_damping" size="6" data="3.490658503988659 3.490658503988659 5.729577951308232e-07 5.729577951308232e-07 0.10313240312354818 0.017453292519943295"/>
    <numeric name="restraint:wrist_dev_ligaments" size="6" data="0.35 -0.15 80.0 80.0 0.0 0.06"/>
    <numeric name="restraint:wrist_dev_damping" size="6" data="3.6 3.6 6e-07 6e-07 0.08 0.02"/>
    <numeric name="restraint:wrist_flex_ligaments" size="6" data="1.05 -1.05 28.0 22.0 0.0 0.1"/>
    <numeric name="restraint:wrist_flex_damping" size="6" data="3.6 3.6 6e-07 6e-07 0.03 0.02"/>
    <numeric name="muscle:DEM_BIC" size="38" data="2.0 620.0 0.12 0.19 0.0 10.0 0.0 0.01 0.04 0.01 0.05 1.4706289056333368 0.0 0.0 0.01 1.0 0.4441 0.73 1.8123 0.8616 0.1 0.0 0.25 5.0 0.0 0.15 1.4 0.6 0.9 0.0 0.7 0.2 2.857142857142857 0.75 0.049 28.06122448979592 0.6666666666666666 0.5"/>
    <numeric name="muscle:DEM_TRI" size="38" data="2.0 800.0 0.09 0.11 0.17 10.0 0.0 0.01 0.04 0.01 0.05 1.4706289056333368 0.0 0.0 0.01 1.0 0.4441 0.73 1.8123 0.8616 0.1 0.0 0.25 5.0 0.0 0.15 1.4 0.6 0.9 0.0 0.7 0.2 2.857142857142857 0.75 0.049 28.06122448979592 0.6666666666666666 0.5"/>
    <numeric name="muscle:DEM_DELT" size="38" data="2.0 1100.0 0.09 0.04 0.38 10.0 0.0 0.01 0.04 0.01 0.05 1.4706289056333368 0.0 0.0 0.01 1.0 0.4441 0.73 1.8123 0.8616 0.1 0.0 0.25 5.0 0.0 0.15 1.4 0.6 0.9 0.0 0.7 0.2 2.857142857142857 0.75 0.049 28.06122448979592 0.6666666666666666 0.5"/>
    <numeric name="muscle:DEM_PEC" size="38" data="2.0 500.0 0.15 0.06 0.44 10.0 0.0 0.01 0.04 0.01 0.05 1.4706289056333368 0.0 0.0 0.01 1.0 0.4441 0.73 1.8123 0.8616 0.1 0.0 0.25 5.0 0.0 0.15 1.4 0.6 0.9 0.0 0.7 0.2 2.857142857142857 0.75 0.049 28.06122448979592 0.6666666666666666 0.5"/>
    <numeric name="muscle:DEM_BRA" size="38" data="2.0 990.0 0.086 0.054 0.0 10.0 0.0 0.01 0.04 0.01 0.05 1.4706289056333368 0.0 0.0 0.01 1.0 0.4441 0.73 1.8123 0.8616 0.1 0.0 0.25 5.0 0.0 0.15 1.4 0.6 0.9 0.0 0.7 0.2 2.857142857142857 0.75 0.049 28.06122448979592 0.6666666666666666 0.5"/>
    <numeric name="muscle:DEM_ECR" size="38" data="2.0 300.0 0.07 0.05 0.0 10.0 0.0 0.01 0.04 0.01 0.05 1.4706289056333368 0.0 0.0 0.01 1.0 0.4441 0.73 1.8123 0.8616 0.1 0.0 0.25 5.0 0.0 0.15 1.4 0.6 0.9 0.0 0.7 0.2 2.857142857142857 0.75 0.049 28.06122448979592 0.6666666666666666 0.5"/>
    <text name="restraint:shoulder_elv_ligaments" data="shoulder_elv"/>
    <text name="restraint:shoulder_elv_damping" data="shoulder_elv"/>
    <text name="restraint:elbow_flexion_ligaments" data="elbow_flexion"/>
    <text name="restraint:elbow_flexion_damping" data="elbow_flexion"/>
    <text name="restraint:wrist_dev_ligaments" data="wrist_dev"/>
    <text name="restraint:wrist_dev_damping" data="wrist_dev"/>
    <text name="restraint:wrist_flex_ligaments" data="wrist_flex"/>
    <text name="restraint:wrist_flex_damping" data="wrist_flex"/>
    <text name="opensim_path:DEM_BIC" data="eyJwb2ludHMiOlt7Im5hbWUiOiJERU1fQklDLVAxIiwiYm9keSI6InNob3VsZGVyX2xpbmsiLCJyb3RhdGlvbiI6WzEuMCwwLjAsMC4wLDAuMCwxLjAsMC4wLDAuMCwwLjAsMS4wXSwidHJhbnNsYXRpb24iOlswLjAsMC4wLDAuMF0sImxvY2F0aW9uIjpbMC4wMTUsLTAuMDI1LDAuMDA1XX0seyJuYW1lIjoiREVNX0JJQy1QMiIsImJvZHkiOiJ1cHBlcl9hcm0iLCJyb3RhdGlvbiI6WzEuMCwwLjAsMC4wLDAuMCwxLjAsMC4wLDAuMCwwLjAsMS4wXSwidHJhbnNsYXRpb24iOlswLjAsMC4wLDAuMF0sImxvY2F0aW9uIjpbMC4wMjIsLTAuMDUsMC4wMDRdfSx7Im5hbWUiOiJERU1fQklDLVAzIiwiYm9keSI6InVwcGVyX2FybSIsInJvdGF0aW9uIjpbMS4wLDAuMCwwLjAsMC4wLDEuMCwwLjAsMC4wLDAuMCwxLjBdLCJ0cmFuc2xhdGlvbiI6WzAuMCwwLjAsMC4wXSwibG9jYXRpb24iOlswLjAyMiwtMC4yLC0wLjAwNl19LHsibmFtZSI6IkRFTV9CSUMtUDQiLCJib2R5IjoiZm9yZWFybSIsInJvdGF0aW9uIjpbMC45OTU4ODEwMjUyNzU3MTY0LC0wLjAxNTU4NDAzODA3NDM2NjkyOSwwLjA4OTMyMDMyOTQ1MDE1NjgyLDAuMDExOTUxMTQ1OTYzODIyMDI0LDAuOTk5MDg1MDM1OTUxNjM5NCwwLjA0MTA2NDEwODk5NjMzNDksLTAuMDg5ODc4NTQ5MTk4MDExMDQsLTAuMDM5ODI3NDg2Njc0NTA4MjY0LDAuOTk1MTU2MDc3MDU0ODc3MV0sInRyYW5zbGF0aW9uIjpbLTAuMDAxMjYwMjI5OTk3NDg5OTkzMiwtMC4wMTM2NzMyNjM1MDM2OTE5NDQsLTAuMDAzNTQzMTE4MDQ5NDA2ODFdLCJsb2NhdGlvbiI6WzAuMDEyLC0wLjAzNiwwLjAwMV0sIm1vdmluZyI6W3siY29vcmRpbmF0ZSI6ImVsYm93X2ZsZXhpb24iLCJmdW5jdGlvbiI6eyJraW5kIjoiY3ViaWMiLCJ4IjpbMC4wLDAuNSwxLjAsMS41LDIuMCwyLjVdLCJ5IjpbMC4wMTIsMC4wMTMzNTI1LDAuMDE0NDIsMC4wMTUyMTc1LDAuMDE1NzYsMC4wMTYwNjI1XSwiYiI6WzAuMDAyOTk5OTk5OTk5OTk5OTk2LDAuMDAyNDE1MDAwMDAwMDAwMDAxMywwLjAwMTg2MDAwMDAwMDAwMDAwMDUsMC4wMDEzMzQ5OTk5OTk5OTk5OTg1LDAuMDAwODQsMC4wMDAzNzUwMDAwMDAwMDAwMDMxNV0sImMiOlstMC4wMDA1OTk5OTk5OTk5OTk5OTI0LC0wLjAwMDU2OTk5OTk5OTk5OTk5NzIsLTAuMDAwNTQwMDAwMDAwMDAwMDA0MywtMC4wMDA1MDk5OTk5OTk5OTk5OTk1LC0wLjAwMDQ3OTk5OTk5OTk5OTk5OCwtMC4wMDA0NDk5OTk5OTk5OTk5OTU2NV0sImQiOlsxLjk5OTk5OTk5OTk5OTY4NTRlLTA1LDEuOTk5OTk5OTk5OTk5NTE3NGUtMDUsMi4wMDAwMDAwMDAwMDAzMjVlLTA1LDIuMDAwMDAwMDAwMDAwMDk3NGUtMDUsMi4wMDAwMDAwMDAwMDAxNTdlLTA1LDIuMDAwMDAwMDAwMDAwMTU3ZS0wNV19fSx7ImNvb3JkaW5hdGUiOiJlbGJvd19mbGV4aW9uIiwiZnVuY3Rpb24iOnsia2luZCI6ImN1YmljIiwieCI6WzAuMCwwLjUsMS4wLDEuNSwyLjAsMi41XSwieSI6Wy0wLjAzNiwtMC4wMzU0LC0wLjAzNDYsLTAuMDMzNiwtMC4wMzI0LC0wLjAzMV0sImIiOlswLjAwMDk5OTk5OTk5OTk5OTk4MiwwLjAwMTQwMDAwMDAwMDAwMDAwMSwwLjAwMTgwMDAwMDAwMDAwMDAwNCwwLjAwMjIsMC4wMDI1OTk5OTk5OTk5OTk5OTgsMC4wMDI5OTk5OTk5OTk5OTk5OTU3XSwiYyI6WzAuMDAwNDAwMDAwMDAwMDAwMDI2MSwwLjAwMDQwMDAwMDAwMDAwMDAxMjIsMC4wMDAzOTk5OTk5OTk5OTk5OTM3LDAuMDAwMzk5OTk5OTk5OTk5OTk4NjYsMC4wMDAzOTk5OTk5OTk5OTk5OTc0LDAuMDAwMzk5OTk5OTk5OTk5OTk3MzZdLCJkIjpbLTkuMjY5OTI4NTc0NzUxMDYzZS0xOCwtMS4yMzU5OTA0NzY2MzM0NzVlLTE3LDMuMzA2ODE2NjI2MDgwNzg4NWUtMTgsLTguMTMxNTE2MjkzNjQxMjgzZS0xOSwtNS40MjEwMTA4NjI0Mjc1MjJlLTIwLC01LjQyMTAxMDg2MjQyNzUyMmUtMjBdfX0seyJjb29yZGluYXRlIjoiZWxib3dfZmxleGlvbiIsImZ1bmN0aW9uIjp7ImtpbmQiOiJjdWJpYyIsIngiOlswLjAsMi41XSwieSI6WzAuMDAxLDAuMDA1XSwiYiI6WzAuMDAxNiwwLjAwMTZdLCJjIjpbMC4wLDAuMF0sImQiOlswLjAsMC4wXX19XX1dLCJ3cmFwcyI6W119"/>
    <text name="opensim_path:DEM_TRI" data="eyJwb2ludHMiOlt7Im5hbWUiOiJERU1fVFJJLVAxIiwiYm9keSI6InVwcGVyX2FybSIsInJvdGF0aW9uIjpbMS4wLDAuMCwwLjAsMC4wLDEuMCwwLjAsMC4wLDAuMCwxLjBdLCJ0cmFuc2xhdGlvbiI6WzAuMCwwLjAsMC4wXSwibG9jYXRpb24iOlstMC4wMjIsLTAuMTMsLTAuMDA4XX0seyJuYW1lIjoiREVNX1RSSS1QMiIsImJvZHkiOiJmb3JlYXJtIiwicm90YXRpb24iOlswLjk5NTg4MTAyNTI3NTcxNjQsLTAuMDE1NTg0MDM4MDc0MzY2OTI5LDAuMDg5MzIwMzI5NDUwMTU2ODIsMC4wMTE5NTExNDU5NjM4MjIwMjQsMC45OTkwODUwMzU5NTE2Mzk0LDAuMDQxMDY0MTA4OTk2MzM0OSwtMC4wODk4Nzg1NDkxOTgwMTEwNCwtMC4wMzk4Mjc0ODY2NzQ1MDgyNjQsMC45OTUxNTYwNzcwNTQ4NzcxXSwidHJhbnNsYXRpb24iOlstMC4wMDEyNjAyMjk5OTc0ODk5OTMyLC0wLjAxMzY3MzI2MzUwMzY5MTk0NCwtMC4wMDM1NDMxMTgwNDk0MDY4MV0sImxvY2F0aW9uIjpbLTAuMDIxLDAuMDEyLDAuMDAzXX1dLCJ3cmFwcyI6W3sib2JqZWN0IjoiZWxib3dfY3lsaW5kZXIiLCJtZXRob2QiOiJoeWJyaWQiLCJyYW5nZSI6WzEsMl19XX0="/>
    <text name="opensim_path:DEM_DELT" data="eyJwb2ludHMiOlt7Im5hbWUiOiJERU1fREVMVC1QMSIsImJvZHkiOiJzaG91bGRlcl9saW5rIiwicm90YXRpb24iOlsxLjAsMC4wLDAuMCwwLjAsMS4wLDAuMCwwLjAsMC4wLDEuMF0sInRyYW5zbGF0aW9uIjpbMC4wLDAuMCwwLjBdLCJsb2NhdGlvbiI6Wy0wLjAwNSwtMC4wMSwwLjAyMl19LHsibmFtZSI6IkRFTV9ERUxULVAyIiwiYm9keSI6InVwcGVyX2FybSIsInJvdGF0aW9uIjpbMS4wLDAuMCwwLjAsMC4wLDEuMCwwLjAsMC4wLDAuMCwxLjBdLCJ0cmFuc2xhdGlvbiI6WzAuMCwwLjAsMC4wXSwibG9jYXRpb24iOlswLjAwNCwtMC4xMiwwLjAxMl19XSwid3JhcHMiOlt7Im9iamVjdCI6Imh1bWVyYWxfaGVhZCIsIm1ldGhvZCI6Imh5YnJpZCIsInJhbmdlIjpbMSwyXX1dfQ=="/>
    <text name="opensim_path:DEM_PEC" data="eyJwb2ludHMiOlt7Im5hbWUiOiJERU1fUEVDLVAxIiwiYm9keSI6InRob3JheF9saW5rIiwicm90YXRpb24iOlswLjk5OTk1MDAwMDQxNjY2NTIsMC4wMDk5OTk4MzMzMzQxNjY2NjQsMC4wLC0wLjAwOTk5OTgzMzMzNDE2NjY2NCwwLjk5OTk1MDAwMDQxNjY2NTQsMC4wLDAuMCwwLjAsMS4wXSwidHJhbnNsYXRpb24iOlstMC4wMDQxMTk3OTgwMDE2NzY2NjE1LC0wLjAxMTk1OTQwMDY3MTY2MzMxOSwwLjAwMl0sImxvY2F0aW9uIjpbMC4wODUsLTAuMTIsMC4wMTVdfSx7Im5hbWUiOiJERU1fUEVDLVAyIiwiYm9keSI6InVwcGVyX2FybSIsInJvdGF0aW9uIjpbMS4wLDAuMCwwLjAsMC4wLDEuMCwwLjAsMC4wLDAuMCwxLjBdLCJ0cmFuc2xhdGlvbiI6WzAuMCwwLjAsMC4wXSwibG9jYXRpb24iOlswLjAxNSwtMC4wNywwLjAwNV19XSwid3JhcHMiOlt7Im9iamVjdCI6InRob3JheF9lbGxpcHNvaWQiLCJtZXRob2QiOiJoeWJyaWQiLCJyYW5nZSI6WzEsMl19XX0="/>
    <text name="opensim_path:DEM_BRA" data="eyJwb2ludHMiOlt7Im5hbWUiOiJERU1fQlJBLVAxIiwiYm9keSI6InVwcGVyX2FybSIsInJvdGF0aW9uIjpbMS4wLDAuMCwwLjAsMC4wLDEuMCwwLjAsMC4wLDAuMCwxLjBdLCJ0cmFuc2xhdGlvbiI6WzAuMCwwLjAsMC4wXSwibG9jYXRpb24iOlswLjAxMiwtMC4xNywtMC4wMDRdfSx7Im5hbWUiOiJERU1fQlJBLVAyIiwiYm9keSI6InVwcGVyX2FybSIsInJvdGF0aW9uIjpbMS4wLDAuMCwwLjAsMC4wLDEuMCwwLjAsMC4wLDAuMCwxLjBdLCJ0cmFuc2xhdGlvbiI6WzAuMCwwLjAsMC4wXSwibG9jYXRpb24iOlswLjAyOCwtMC4yNTUsLTAuMDFdLCJhY3RpdmUiOnsiY29vcmRpbmF0ZSI6ImVsYm93X2ZsZXhpb24iLCJsbyI6MC4wLCJoaSI6MS4zfX0seyJuYW1lIjoiREVNX0JSQS1QMyIsImJvZHkiOiJmb3JlYXJtIiwicm90YXRpb24iOlswLjk5NTg4MTAyNTI3NTcxNjQsLTAuMDE1NTg0MDM4MDc0MzY2OTI5LDAuMDg5MzIwMzI5NDUwMTU2ODIsMC4wMTE5NTExNDU5NjM4MjIwMjQsMC45OTkwODUwMzU5NTE2Mzk0LDAuMDQxMDY0MTA4OTk2MzM0OSwtMC4wODk4Nzg1NDkxOTgwMTEwNCwtMC4wMzk4Mjc0ODY2NzQ1MDgyNjQsMC45OTUxNTYwNzcwNTQ4NzcxXSwidHJhbnNsYXRpb24iOlstMC4wMDEyNjAyMjk5OTc0ODk5OTMyLC0wLjAxMzY3MzI2MzUwMzY5MTk0NCwtMC4wMDM1NDMxMTgwNDk0MDY4MV0sImxvY2F0aW9uIjpbMC4wMDksLTAuMDMsMC4wMDFdfV0sIndyYXBzIjpbXX0="/>
    <text name="opensim_path:DEM_ECR" data="eyJwb2ludHMiOlt7Im5hbWUiOiJERU1fRUNSLVAxIiwiYm9keSI6ImZvcmVhcm0iLCJyb3RhdGlvbiI6WzAuOTk1ODgxMDI1Mjc1NzE2NCwtMC4wMTU1ODQwMzgwNzQzNjY5MjksMC4wODkzMjAzMjk0NTAxNTY4MiwwLjAxMTk1MTE0NTk2MzgyMjAyNCwwLjk5OTA4NTAzNTk1MTYzOTQsMC4wNDEwNjQxMDg5OTYzMzQ5LC0wLjA4OTg3ODU0OTE5ODAxMTA0LC0wLjAzOTgyNzQ4NjY3NDUwODI2NCwwLjk5NTE1NjA3NzA1NDg3NzFdLCJ0cmFuc2xhdGlvbiI6Wy0wLjAwMTI2MDIyOTk5NzQ4OTk5MzIsLTAuMDEzNjczMjYzNTAzNjkxOTQ0LC0wLjAwMzU0MzExODA0OTQwNjgxXSwibG9jYXRpb24iOlstMC4wMTIsLTAuMTcsMC4wMTJdfSx7Im5hbWUiOiJERU1fRUNSLVAyIiwiYm9keSI6ImhhbmQiLCJyb3RhdGlvbiI6WzEuMCwwLjAsMC4wLDAuMCwxLjAsMC4wLDAuMCwwLjAsMS4wXSwidHJhbnNsYXRpb24iOlswLjAsMC4wLDAuMF0sImxvY2F0aW9uIjpbLTAuMDEsLTAuMDYsMC4wMDRdfV0sIndyYXBzIjpbeyJvYmplY3QiOiJ3cmlzdF90b3J1cyIsIm1ldGhvZCI6Imh5YnJpZCIsInJhbmdlIjpbMSwyXX1dfQ=="/>
    <text name="opensim_wrap:elbow_cylinder" data="eyJraW5kIjoiY3lsaW5kZXIiLCJib2R5IjoidXBwZXJfYXJtIiwicm90YXRpb24iOlswLjk4NTM2NzQ1MzQ1NDkwMjcsLTAuMDIwNjk1NzU4ODg4NTU2MjY1LC0wLjE2OTE4MjM0OTA2Njk5NjAzLDAuMDA5OTY3NDI1MjEyNDkxNDY2LDAuOTk3ODk4OTcxNzYzMjYzNSwtMC4wNjQwMTc5MDgzNDE3NjcxNSwwLjE3MDE1MTc5MTM3MDAzOTc1LDAuMDYxMzk0ODUwOTA2NjM3NTYsMC45ODM1MDM0NTIwNDA1NzAzXSwidHJhbnNsYXRpb24iOlswLjAwNTgsLTAuMjkxNSwtMC4wMTI0XSwiZGltZW5zaW9ucyI6WzAuMDE1LDAuMV0sInF1YWRyYW50IjoiLXgiLCJhY3RpdmUiOnRydWV9"/>
    <text name="opensim_wrap:humeral_head" data="eyJraW5kIjoic3BoZXJlIiwiYm9keSI6InVwcGVyX2FybSIsInJvdGF0aW9uIjpbMS4wLDAuMCwwLjAsMC4wLDEuMCwwLjAsMC4wLDAuMCwxLjBdLCJ0cmFuc2xhdGlvbiI6WzAuMCwwLjAsMC4wXSwiZGltZW5zaW9ucyI6WzAuMDNdLCJxdWFkcmFudCI6ImFsbCIsImFjdGl2ZSI6dHJ1ZX0="/>
    <text name="opensim_wrap:thorax_ellipsoid" data="eyJraW5kIjoiZWxsaXBzb2lkIiwiYm9keSI6InRob3JheF9saW5rIiwicm90YXRpb24iOlswLjk5OTk1MDAwMDQxNjY2NTIsMC4wMDk5OTk4MzMzMzQxNjY2NjQsMC4wLC0wLjAwOTk5OTgzMzMzNDE2NjY2NCwwLjk5OTk1MDAwMDQxNjY2NTQsMC4wLDAuMCwwLjAsMS4wXSwidHJhbnNsYXRpb24iOlstMC4wMzU3MTgyNzEzNDc2NDMyOCwtMC4xNzE2NTE0MDU3MzgzMDQ3OSwwLjAyMl0sImRpbWVuc2lvbnMiOlswLjEsMC4xNywwLjEzXSwicXVhZHJhbnQiOiJhbGwiLCJhY3RpdmUiOnRydWV9"/>
    <text name="opensim_wrap:wrist_torus" data="eyJraW5kIjoidG9ydXMiLCJib2R5IjoiZm9yZWFybSIsInJvdGF0aW9uIjpbMC45OTU4ODEwMjUyNzU3MTY0LDAuMDg5MzIwMzg2NjkyOTIyNDMsMC4wMTU1ODM3MDk5ODIzNzE4MjYsMC4wMTE5NTExNDU5NjM4MjIwMjQsMC4wNDEwNjA0MzkxNTE4MDUxMzUsLTAuOTk5MDg1MTg2NzgxNzk0MSwtMC4wODk4Nzg1NDkxOTgwMTEwNCwwLjk5NTE1NjIyMzM0MjY5MDgsMC4wMzk4MjM4MzEyNjE4NTg3MV0sInRyYW5zbGF0aW9uIjpbLTAuMDAxOTQ5OTE3MjMzNDkwODc0LC0wLjI0ODc4OTg4NDkwMjEyNzc1LDAuMDI0MzA4MjQ5NDg3OTUyOTldLCJkaW1lbnNpb25zIjpbMC4wMDgsMC4wMl0sInF1YWRyYW50IjoiYWxsIiwiYWN0aXZlIjp0cnVlfQ=="/>
    <text name="paths:default" data="opensim"/>
  </custom>

  <keyframe>
    <key name="default" qpos="-0.08076923076923076 0.08 0.5 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0"/>
  </keyframe>
</mujoco>
