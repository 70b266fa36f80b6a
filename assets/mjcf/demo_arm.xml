<mujoco model="demo_arm">
  <compiler angle="radian" inertiafromgeom="false"/>

  <option timestep="0.001" gravity="0.0 -9.80665 0.0" integrator="RK4">
    <flag contact="disable"/>
  </option>

  <size nkey="1"/>

  <worldbody>
    <body name="thorax_link" pos="0.018 1.36 -0.024" quat="0.9973513752080986 0.016685957383311766 -0.07011992165458099 0.009747296233951248">
      <inertial pos="-0.05096751718724742 -0.19650015824870892 0.006" mass="16.8" fullinertia="0.2451122921234934 0.12788770787650658 0.221 0.005028838039772797 -0.003051845801287662 0.00483075948533591"/>
      <geom name="visual:thorax_link:capsule:0" size="0.00677985 0.0847482" pos="-0.0146593 -0.0158542 0.086" quat="0.0664379 -0.345867 0.935928 0" type="capsule" contype="0" conaffinity="0" group="2" rgba="0.75 0.72 0.66 1"/>
      <geom name="DEM_PEC/thorax_ellipsoid" size="0.110726 0.17" pos="-0.0364199 -0.171258 0.0221909" quat="-0.179111 0.700773 0.654268 0.22084" type="cylinder" contype="0" conaffinity="0" group="3" rgba="0.3 0.5 0.9 0.3"/>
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
          <joint name="shoulder_elv" axis="-0.7717483893031464 0.040017509751982275 0.634667647293644" limited="false"/>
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
              <geom name="visual:hand:capsule:0" size="0.00545187 0.0681484" pos="0.0038 -0.068 0.0024" quat="0.694544 -0.718329 -0.0401419 0" type="capsule" contype="0" conaffinity="0" group="2" rgba="0.75 0.72 0.66 1"/>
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
          <body name="DEM_BRA/DEM_BRA-P2" pos="0.028143715560350356 -0.2557634889143613 -0.010053893335131384" quat="1.0 0.0 0.0 0.0">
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
    <joint name="couple:DEM_BRA/DEM_BRA-P2/x" joint1="DEM_BRA/DEM_BRA-P2/x" joint2="elbow_flexion" polycoef="0.0 0.0006746443172448383 -0.006313990061882529 4.889027489195024e-05 0.0006477712092919267" solref="0.001" solimp="0.9999 0.9999"/>
    <joint name="couple:DEM_BRA/DEM_BRA-P2/y" joint1="DEM_BRA/DEM_BRA-P2/y" joint2="elbow_flexion" polycoef="0.0 -0.003584047935363169 0.03354307220375081 -0.00025972958536341073 -0.0034412845493633744" solref="0.001" solimp="0.9999 0.9999"/>
    <joint name="couple:DEM_BRA/DEM_BRA-P2/z" joint1="DEM_BRA/DEM_BRA-P2/z" joint2="elbow_flexion" polycoef="0.0 -0.00025299161896681546 0.002367746273205948 -1.8333853084480432e-05 -0.0002429142034844728" solref="0.001" solimp="0.9999 0.9999"/>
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
    <text name="opensim_path:DEM_BIC" data="eyJwb2ludHMiOlt7Im5hbWUiOiJERU1fQklDLVAxIiwiYm9keSI6InNob3VsZGVyX2xpbmsiLCJyb3RhdGlvbiI6WzEuMCwwLjAsMC4wLDAuMCwxLjAsMC4wLDAuMCwwLjAsMS4wXSwidHJhbnNsYXRpb24iOlswLjAsMC4wLDAuMF0sImxvY2F0aW9uIjpbMC4wMTUsLTAuMDI1LDAuMDA1XX0seyJuYW1lIjoiREVNX0JJQy1QMiIsImJvZHkiOiJ1cHBlcl9hcm0iLCJyb3RhdGlvbiI6WzEuMCwwLjAsMC4wLDAuMCwxLjAsMC4wLDAuMCwwLjAsMS4wXSwidHJhbnNsYXRpb24iOlswLjAsMC4wLDAuMF0sImxvY2F0aW9uIjpbMC4wMjIsLTAuMDUsMC4wMDRdfSx7Im5hbWUiOiJERU1fQklDLVAzIiwiYm9keSI6InVwcGVyX2FybSIsInJvdGF0aW9uIjpbMS4wLDAuMCwwLjAsMC4wLDEuMCwwLjAsMC4wLDAuMCwxLjBdLCJ0cmFuc2xhdGlvbiI6WzAuMCwwLjAsMC4wXSwibG9jYXRpb24iOlswLjAyMiwtMC4yLC0wLjAwNl19LHsibmFtZSI6IkRFTV9CSUMtUDQiLCJib2R5IjoiZm9yZWFybSIsInJvdGF0aW9uIjpbMC45OTU4ODEwMjUyNzU3MTY0LC0wLjAxNTU4NDAzODA3NDM2NjkzLDAuMDg5MzIwMzI5NDUwMTU2ODIsMC4wMTE5NTExNDU5NjM4MjIwMjQsMC45OTkwODUwMzU5NTE2Mzk0LDAuMDQxMDY0MTA4OTk2MzM0OSwtMC4wODk4Nzg1NDkxOTgwMTEwNCwtMC4wMzk4Mjc0ODY2NzQ1MDgyNjQsMC45OTUxNTYwNzcwNTQ4NzcxXSwidHJhbnNsYXRpb24iOlstMC4wMDEyNjAyMjk5OTc0ODk5OTMyLC0wLjAxMzY3MzI2MzUwMzY5MTk0NCwtMC4wMDM1NDMxMTgwNDk0MDY4MV0sImxvY2F0aW9uIjpbMC4wMTIsLTAuMDM2LDAuMDAxXSwibW92aW5nIjpbeyJjb29yZGluYXRlIjoiZWxib3dfZmxleGlvbiIsImZ1bmN0aW9uIjp7ImtpbmQiOiJjdWJpYyIsIngiOlswLjAsMC41LDEuMCwxLjUsMi4wLDIuNV0sInkiOlswLjAxMiwwLjAxMzM1MjUsMC4wMTQ0MiwwLjAxNTIxNzUsMC4wMTU3NiwwLjAxNjA2MjVdLCJiIjpbMC4wMDI5OTk5OTk5OTk5OTk5OTYsMC4wMDI0MTUwMDAwMDAwMDAwMDEzLDAuMDAxODYwMDAwMDAwMDAwMDAwNSwwLjAwMTMzNDk5OTk5OTk5OTk5ODUsMC4wMDA4NCwwLjAwMDM3NTAwMDAwMDAwMDAwMzE1XSwiYyI6Wy0wLjAwMDU5OTk5OTk5OTk5OTk5MjQsLTAuMDAwNTY5OTk5OTk5OTk5OTk3MiwtMC4wMDA1NDAwMDAwMDAwMDAwMDQzLC0wLjAwMDUwOTk5OTk5OTk5OTk5OTUsLTAuMDAwNDc5OTk5OTk5OTk5OTk4LC0wLjAwMDQ0OTk5OTk5OTk5OTk5NTY1XSwiZCI6WzEuOTk5OTk5OTk5OTk5Njg1NGUtMDUsMS45OTk5OTk5OTk5OTk1MTc0ZS0wNSwyLjAwMDAwMDAwMDAwMDMyNWUtMDUsMi4wMDAwMDAwMDAwMDAwOTc0ZS0wNSwyLjAwMDAwMDAwMDAwMDE1N2UtMDUsMi4wMDAwMDAwMDAwMDAxNTdlLTA1XX19LHsiY29vcmRpbmF0ZSI6ImVsYm93X2ZsZXhpb24iLCJmdW5jdGlvbiI6eyJraW5kIjoiY3ViaWMiLCJ4IjpbMC4wLDAuNSwxLjAsMS41LDIuMCwyLjVdLCJ5IjpbLTAuMDM2LC0wLjAzNTQsLTAuMDM0NiwtMC4wMzM2LC0wLjAzMjQsLTAuMDMxXSwiYiI6WzAuMDAwOTk5OTk5OTk5OTk5OTgyLDAuMDAxNDAwMDAwMDAwMDAwMDAxLDAuMDAxODAwMDAwMDAwMDAwMDA0LDAuMDAyMiwwLjAwMjU5OTk5OTk5OTk5OTk5OCwwLjAwMjk5OTk5OTk5OTk5OTk5NTddLCJjIjpbMC4wMDA0MDAwMDAwMDAwMDAwMjYxLDAuMDAwNDAwMDAwMDAwMDAwMDEyMiwwLjAwMDM5OTk5OTk5OTk5OTk5MzcsMC4wMDAzOTk5OTk5OTk5OTk5OTg2NiwwLjAwMDM5OTk5OTk5OTk5OTk5NzQsMC4wMDAzOTk5OTk5OTk5OTk5OTczNl0sImQiOlstOS4yNjk5Mjg1NzQ3NTEwNjNlLTE4LC0xLjIzNTk5MDQ3NjYzMzQ3NWUtMTcsMy4zMDY4MTY2MjYwODA3ODg1ZS0xOCwtOC4xMzE1MTYyOTM2NDEyODNlLTE5LC01LjQyMTAxMDg2MjQyNzUyMmUtMjAsLTUuNDIxMDEwODYyNDI3NTIyZS0yMF19fSx7ImNvb3JkaW5hdGUiOiJlbGJvd19mbGV4aW9uIiwiZnVuY3Rpb24iOnsia2luZCI6ImN1YmljIiwieCI6WzAuMCwyLjVdLCJ5IjpbMC4wMDEsMC4wMDVdLCJiIjpbMC4wMDE2LDAuMDAxNl0sImMiOlswLjAsMC4wXSwiZCI6WzAuMCwwLjBdfX1dfV0sIndyYXBzIjpbXX0="/>
    <text name="opensim_path:DEM_TRI" data="eyJwb2ludHMiOlt7Im5hbWUiOiJERU1fVFJJLVAxIiwiYm9keSI6InVwcGVyX2FybSIsInJvdGF0aW9uIjpbMS4wLDAuMCwwLjAsMC4wLDEuMCwwLjAsMC4wLDAuMCwxLjBdLCJ0cmFuc2xhdGlvbiI6WzAuMCwwLjAsMC4wXSwibG9jYXRpb24iOlstMC4wMjIsLTAuMTMsLTAuMDA4XX0seyJuYW1lIjoiREVNX1RSSS1QMiIsImJvZHkiOiJmb3JlYXJtIiwicm90YXRpb24iOlswLjk5NTg4MTAyNTI3NTcxNjQsLTAuMDE1NTg0MDM4MDc0MzY2OTMsMC4wODkzMjAzMjk0NTAxNTY4MiwwLjAxMTk1MTE0NTk2MzgyMjAyNCwwLjk5OTA4NTAzNTk1MTYzOTQsMC4wNDEwNjQxMDg5OTYzMzQ5LC0wLjA4OTg3ODU0OTE5ODAxMTA0LC0wLjAzOTgyNzQ4NjY3NDUwODI2NCwwLjk5NTE1NjA3NzA1NDg3NzFdLCJ0cmFuc2xhdGlvbiI6Wy0wLjAwMTI2MDIyOTk5NzQ4OTk5MzIsLTAuMDEzNjczMjYzNTAzNjkxOTQ0LC0wLjAwMzU0MzExODA0OTQwNjgxXSwibG9jYXRpb24iOlstMC4wMjEsMC4wMTIsMC4wMDNdfV0sIndyYXBzIjpbeyJvYmplY3QiOiJlbGJvd19jeWxpbmRlciIsIm1ldGhvZCI6Imh5YnJpZCIsInJhbmdlIjpbMSwyXX1dfQ=="/>
    <text name="opensim_path:DEM_DELT" data="eyJwb2ludHMiOlt7Im5hbWUiOiJERU1fREVMVC1QMSIsImJvZHkiOiJzaG91bGRlcl9saW5rIiwicm90YXRpb24iOlsxLjAsMC4wLDAuMCwwLjAsMS4wLDAuMCwwLjAsMC4wLDEuMF0sInRyYW5zbGF0aW9uIjpbMC4wLDAuMCwwLjBdLCJsb2NhdGlvbiI6Wy0wLjAwNSwtMC4wMSwwLjAyMl19LHsibmFtZSI6IkRFTV9ERUxULVAyIiwiYm9keSI6InVwcGVyX2FybSIsInJvdGF0aW9uIjpbMS4wLDAuMCwwLjAsMC4wLDEuMCwwLjAsMC4wLDAuMCwxLjBdLCJ0cmFuc2xhdGlvbiI6WzAuMCwwLjAsMC4wXSwibG9jYXRpb24iOlswLjAwNCwtMC4xMiwwLjAxMl19XSwid3JhcHMiOlt7Im9iamVjdCI6Imh1bWVyYWxfaGVhZCIsIm1ldGhvZCI6Imh5YnJpZCIsInJhbmdlIjpbMSwyXX1dfQ=="/>
    <text name="opensim_path:DEM_PEC" data="eyJwb2ludHMiOlt7Im5hbWUiOiJERU1fUEVDLVAxIiwiYm9keSI6InRob3JheF9saW5rIiwicm90YXRpb24iOlswLjk5OTk1MDAwMDQxNjY2NTIsMC4wMDk5OTk4MzMzMzQxNjY2NjQsMC4wLC0wLjAwOTk5OTgzMzMzNDE2NjY2NCwwLjk5OTk1MDAwMDQxNjY2NTQsMC4wLDAuMCwwLjAsMS4wXSwidHJhbnNsYXRpb24iOlstMC4wMDQxMTk3OTgwMDE2NzY2NjE1LC0wLjAxMTk1OTQwMDY3MTY2MzMxOSwwLjAwMl0sImxvY2F0aW9uIjpbMC4wODUsLTAuMTIsMC4wMTVdfSx7Im5hbWUiOiJERU1fUEVDLVAyIiwiYm9keSI6InVwcGVyX2FybSIsInJvdGF0aW9uIjpbMS4wLDAuMCwwLjAsMC4wLDEuMCwwLjAsMC4wLDAuMCwxLjBdLCJ0cmFuc2xhdGlvbiI6WzAuMCwwLjAsMC4wXSwibG9jYXRpb24iOlswLjAxNSwtMC4wNywwLjAwNV19XSwid3JhcHMiOlt7Im9iamVjdCI6InRob3JheF9lbGxpcHNvaWQiLCJtZXRob2QiOiJoeWJyaWQiLCJyYW5nZSI6WzEsMl19XX0="/>
    <text name="opensim_path:DEM_BRA" data="eyJwb2ludHMiOlt7Im5hbWUiOiJERU1fQlJBLVAxIiwiYm9keSI6InVwcGVyX2FybSIsInJvdGF0aW9uIjpbMS4wLDAuMCwwLjAsMC4wLDEuMCwwLjAsMC4wLDAuMCwxLjBdLCJ0cmFuc2xhdGlvbiI6WzAuMCwwLjAsMC4wXSwibG9jYXRpb24iOlswLjAxMiwtMC4xNywtMC4wMDRdfSx7Im5hbWUiOiJERU1fQlJBLVAyIiwiYm9keSI6InVwcGVyX2FybSIsInJvdGF0aW9uIjpbMS4wLDAuMCwwLjAsMC4wLDEuMCwwLjAsMC4wLDAuMCwxLjBdLCJ0cmFuc2xhdGlvbiI6WzAuMCwwLjAsMC4wXSwibG9jYXRpb24iOlswLjAyOCwtMC4yNTUsLTAuMDFdLCJhY3RpdmUiOnsiY29vcmRpbmF0ZSI6ImVsYm93X2ZsZXhpb24iLCJsbyI6MC4wLCJoaSI6MS4zfX0seyJuYW1lIjoiREVNX0JSQS1QMyIsImJvZHkiOiJmb3JlYXJtIiwicm90YXRpb24iOlswLjk5NTg4MTAyNTI3NTcxNjQsLTAuMDE1NTg0MDM4MDc0MzY2OTMsMC4wODkzMjAzMjk0NTAxNTY4MiwwLjAxMTk1MTE0NTk2MzgyMjAyNCwwLjk5OTA4NTAzNTk1MTYzOTQsMC4wNDEwNjQxMDg5OTYzMzQ5LC0wLjA4OTg3ODU0OTE5ODAxMTA0LC0wLjAzOTgyNzQ4NjY3NDUwODI2NCwwLjk5NTE1NjA3NzA1NDg3NzFdLCJ0cmFuc2xhdGlvbiI6Wy0wLjAwMTI2MDIyOTk5NzQ4OTk5MzIsLTAuMDEzNjczMjYzNTAzNjkxOTQ0LC0wLjAwMzU0MzExODA0OTQwNjgxXSwibG9jYXRpb24iOlswLjAwOSwtMC4wMywwLjAwMV19XSwid3JhcHMiOltdfQ=="/>
    <text name="opensim_path:DEM_ECR" data="eyJwb2ludHMiOlt7Im5hbWUiOiJERU1fRUNSLVAxIiwiYm9keSI6ImZvcmVhcm0iLCJyb3RhdGlvbiI6WzAuOTk1ODgxMDI1Mjc1NzE2NCwtMC4wMTU1ODQwMzgwNzQzNjY5MywwLjA4OTMyMDMyOTQ1MDE1NjgyLDAuMDExOTUxMTQ1OTYzODIyMDI0LDAuOTk5MDg1MDM1OTUxNjM5NCwwLjA0MTA2NDEwODk5NjMzNDksLTAuMDg5ODc4NTQ5MTk4MDExMDQsLTAuMDM5ODI3NDg2Njc0NTA4MjY0LDAuOTk1MTU2MDc3MDU0ODc3MV0sInRyYW5zbGF0aW9uIjpbLTAuMDAxMjYwMjI5OTk3NDg5OTkzMiwtMC4wMTM2NzMyNjM1MDM2OTE5NDQsLTAuMDAzNTQzMTE4MDQ5NDA2ODFdLCJsb2NhdGlvbiI6Wy0wLjAxMiwtMC4xNywwLjAxMl19LHsibmFtZSI6IkRFTV9FQ1ItUDIiLCJib2R5IjoiaGFuZCIsInJvdGF0aW9uIjpbMS4wLDAuMCwwLjAsMC4wLDEuMCwwLjAsMC4wLDAuMCwxLjBdLCJ0cmFuc2xhdGlvbiI6WzAuMCwwLjAsMC4wXSwibG9jYXRpb24iOlstMC4wMSwtMC4wNiwwLjAwNF19XSwid3JhcHMiOlt7Im9iamVjdCI6IndyaXN0X3RvcnVzIiwibWV0aG9kIjoiaHlicmlkIiwicmFuZ2UiOlsxLDJdfV19"/>
    <text name="opensim_wrap:elbow_cylinder" data="eyJraW5kIjoiY3lsaW5kZXIiLCJib2R5IjoidXBwZXJfYXJtIiwicm90YXRpb24iOlswLjk4NTM2NzQ1MzQ1NDkwMjcsLTAuMDIwNjk1NzU4ODg4NTU2MjY1LC0wLjE2OTE4MjM0OTA2Njk5NjAzLDAuMDA5OTY3NDI1MjEyNDkxNDY2LDAuOTk3ODk4OTcxNzYzMjYzNSwtMC4wNjQwMTc5MDgzNDE3NjcxNSwwLjE3MDE1MTc5MTM3MDAzOTc1LDAuMDYxMzk0ODUwOTA2NjM3NTYsMC45ODM1MDM0NTIwNDA1NzAzXSwidHJhbnNsYXRpb24iOlswLjAwNTgsLTAuMjkxNSwtMC4wMTI0XSwiZGltZW5zaW9ucyI6WzAuMDE1LDAuMV0sInF1YWRyYW50IjoiLXgiLCJhY3RpdmUiOnRydWV9"/>
    <text name="opensim_wrap:humeral_head" data="eyJraW5kIjoic3BoZXJlIiwiYm9keSI6InVwcGVyX2FybSIsInJvdGF0aW9uIjpbMS4wLDAuMCwwLjAsMC4wLDEuMCwwLjAsMC4wLDAuMCwxLjBdLCJ0cmFuc2xhdGlvbiI6WzAuMCwwLjAsMC4wXSwiZGltZW5zaW9ucyI6WzAuMDNdLCJxdWFkcmFudCI6ImFsbCIsImFjdGl2ZSI6dHJ1ZX0="/>
    <text name="opensim_wrap:thorax_ellipsoid" data="eyJraW5kIjoiZWxsaXBzb2lkIiwiYm9keSI6InRob3JheF9saW5rIiwicm90YXRpb24iOlswLjk5OTk1MDAwMDQxNjY2NTIsMC4wMDk5OTk4MzMzMzQxNjY2NjQsMC4wLC0wLjAwOTk5OTgzMzMzNDE2NjY2NCwwLjk5OTk1MDAwMDQxNjY2NTQsMC4wLDAuMCwwLjAsMS4wXSwidHJhbnNsYXRpb24iOlstMC4wMzU3MTgyNzEzNDc2NDMyOCwtMC4xNzE2NTE0MDU3MzgzMDQ3OSwwLjAyMl0sImRpbWVuc2lvbnMiOlswLjEsMC4xNywwLjEzXSwicXVhZHJhbnQiOiJhbGwiLCJhY3RpdmUiOnRydWV9"/>
    <text name="opensim_wrap:wrist_torus" data="eyJraW5kIjoidG9ydXMiLCJib2R5IjoiZm9yZWFybSIsInJvdGF0aW9uIjpbMC45OTU4ODEwMjUyNzU3MTY0LDAuMDg5MzIwMzg2NjkyOTIyNDMsMC4wMTU1ODM3MDk5ODIzNzE4MjcsMC4wMTE5NTExNDU5NjM4MjIwMjQsMC4wNDEwNjA0MzkxNTE4MDUxMzUsLTAuOTk5MDg1MTg2NzgxNzk0MSwtMC4wODk4Nzg1NDkxOTgwMTEwNCwwLjk5NTE1NjIyMzM0MjY5MDgsMC4wMzk4MjM4MzEyNjE4NTg3MV0sInRyYW5zbGF0aW9uIjpbLTAuMDAxOTQ5OTE3MjMzNDkwODczNiwtMC4yNDg3ODk4ODQ5MDIxMjc3NSwwLjAyNDMwODI0OTQ4Nzk1Mjk5XSwiZGltZW5zaW9ucyI6WzAuMDA4LDAuMDJdLCJxdWFkcmFudCI6ImFsbCIsImFjdGl2ZSI6dHJ1ZX0="/>
    <text name="paths:default" data="opensim"/>
  </custom>

  <keyframe>
    <key name="default" qpos="-0.08076923076923076 0.08 0.5 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0"/>
  </keyframe>
</mujoco>
