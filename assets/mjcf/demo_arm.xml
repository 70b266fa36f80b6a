<mujoco model="demo_arm">
  <compiler angle="radian" inertiafromgeom="false"/>

  <option timestep="0.001" gravity="0.0 -9.80665 0.0" integrator="RK4">
    <flag contact="disable"/>
  </option>

  <size nkey="1"/>

  <worldbody>
    <body name="thorax_link" pos="0.018 1.36 -0.024" quat="0.9973513752080986 0.016685957383311766 -0.07011992165458099 0.009747296233951248">
      <inertial pos="-0.05096751718724742 -0.19650015824870892 0.006" mass="16.8" fullinertia="0.2451122921234934 0.12788770787650658 0.221 0.005028838039772797 -0.003051845801287662 0.00483075948533591"/>
      <site name="thorax_link" pos="-0.0041197980016766615 -0.011959400671663319 0.002" quat="0.9999875000260416 0.0 0.0 -0.004999979166692708"/>
      <body name="shoulder_link" pos="-0.02519874667709996 -0.019749004174979143 0.17" quat="0.997751383380491 -0.0011992001791792776 0.05995201407790342 -0.02994152449775769">
        <inertial pos="-0.032 -0.021 -0.018" mass="0.52" fullinertia="0.00061 0.00052 0.00043 4.5e-05 -3.8e-05 2.9e-05"/>
        <joint name="girdle_r1" axis="0.10992856988873677 0.9593766090289753 -0.25983115973701415" limited="false"/>
        <joint name="girdle_r2" axis="-0.9022584746700504 0.35087829181613067 -0.25062735129723623" limited="false"/>
        <site name="shoulder_link" pos="0.0 0.0 0.0" quat="1.0 0.0 0.0 0.0"/>
        <body name="upper_arm" pos="-0.012 -0.04649527535436437 0.008685047247873796" quat="0.998088244480025 0.014972446617541053 0.059957260655201294 0.0008994263678174819">
          <inertial pos="0.0046 -0.152 -0.0072" mass="1.93" fullinertia="0.01318 0.00224 0.01262 -0.00041 0.00019 0.00063"/>
          <joint name="shoulder_elv" axis="-0.7717483893031464 0.040017509751982275 0.634667647293644" limited="false"/>
          <site name="upper_arm" pos="0.0 0.0 0.0" quat="1.0 0.0 0.0 0.0"/>
          <body name="forearm" pos="0.0058 -0.2915 -0.0124" quat="0.9958375717528858 0.03148424070495041 -0.0851881245652681 0.007697837722439516">
            <inertial pos="0.011189117005046835 -0.13083408404267718 0.015347511634172306" mass="1.27" fullinertia="0.007082439189698448 0.0012405826053063364 0.006526978204995214 0.00047007566075188417 -0.00018540960442178404 0.0006976280307821773"/>
            <joint name="elbow_flexion" limited="false" axis="0.0 0.0 1.0"/>
            <site name="forearm" pos="-0.0012602299974899932 -0.013673263503691944 -0.00354311804940681" quat="0.9987645040601705 -0.020247915134649665 0.04485513800292507 0.006892311432337934"/>
            <body name="hand" pos="0.01839771131889687 -0.2593098452656388 0.023619448904176277" quat="0.9985763847073198 -0.021473620200739542 0.044281430736097714 -0.020572856687814292">
              <inertial pos="0.0038 -0.068 0.0024" mass="0.46" fullinertia="0.00094 0.00027 0.00081 4.2e-05 1.5e-05 -6.6e-05"/>
              <joint name="wrist_dev" axis="0.9016243864569252 -0.100180489606325 -0.42075804834656505" limited="false"/>
              <joint name="wrist_r3" axis="0.2800330507721922 0.060007080165469746 0.9581130626420004" limited="false"/>
              <joint name="wrist_flex" axis="-0.12001055953523733 -0.2200193591479351 0.9680851962509144" limited="false"/>
              <site name="hand" pos="0.0 0.0 0.0" quat="1.0 0.0 0.0 0.0"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <equality>
    <joint name="couple:girdle_r1" joint1="girdle_r1" joint2="shoulder_elv" polycoef="0.0 -0.16153846153846158 0.0 0.0 0.0" solref="0.001" solimp="0.9999 0.9999"/>
    <joint name="couple:girdle_r2" joint1="girdle_r2" joint2="shoulder_elv" polycoef="0.019999999999999907 0.12000000000000004 0.0 0.0 0.0" solref="0.001" solimp="0.9999 0.9999"/>
    <joint name="couple:wrist_r3" joint1="wrist_r3" joint2="wrist_flex" solref="0.001" solimp="0.9999 0.9999" polycoef="0.0 1.0 0.0 0.0 0.0"/>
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
    <key name="default" qpos="-0.08076923076923076 0.08 0.5 0.0 0.0 0.0 0.0"/>
  </keyframe>
</mujoco>
