<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="adcs_gnc" guid="{e50ff325-76ef-55a6-9d8b-4b6a840c3a9e}" description="ADCS flight software: q-method, gyro-less MEKF, B-dot detumbling, PD inertial pointing with wheel/magnetorquer allocation and magnetic unloading, mode manager" version="0.1.0" generationTool="adcs_fmi2 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="adcs_gnc" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="km" factor="0.001"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="d">
      <BaseUnit s="1" factor="86400"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
      <DisplayUnit name="arcsec" factor="206264.80624709636"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
    </Unit>
    <Unit name="T">
      <BaseUnit kg="1" s="-2" A="-1"/>
      <DisplayUnit name="nT" factor="1000000000"/>
      <DisplayUnit name="uT" factor="1000000"/>
    </Unit>
    <Unit name="nT">
      <BaseUnit kg="1" s="-2" A="-1" factor="1e-9"/>
    </Unit>
    <Unit name="A.m2">
      <BaseUnit m="2" A="1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="mN.m" factor="1000"/>
    </Unit>
    <Unit name="N.m.s">
      <BaseUnit kg="1" m="2" s="-1"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
      <DisplayUnit name="deg/s2" factor="57.29577951308232"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Mode switches, resets and other events of the model (debug)"/>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning"/>
    <Category name="logStatusError" description="Calls that return fmi2Error: refused values, illegal call sequences"/>
    <Category name="logStatusFatal" description="Calls that return fmi2Fatal: internal failures"/>
    <Category name="logCalls" description="Every FMI function call (debug)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="17030" stepSize="0.1"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="mag_b[1]" valueReference="0" description="Measured magnetic field, body axes (|value| &lt;= 1e3 T keeps |b|^2 finite; the GNC gates implausible fields)" causality="input" variability="continuous">
      <Real start="2e-5" unit="T" displayUnit="nT" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="mag_b[2]" valueReference="1" description="Measured magnetic field, body axes (|value| &lt;= 1e3 T keeps |b|^2 finite; the GNC gates implausible fields)" causality="input" variability="continuous">
      <Real start="-1e-5" unit="T" displayUnit="nT" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="mag_b[3]" valueReference="2" description="Measured magnetic field, body axes (|value| &lt;= 1e3 T keeps |b|^2 finite; the GNC gates implausible fields)" causality="input" variability="continuous">
      <Real start="3e-5" unit="T" displayUnit="nT" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="mag_valid" valueReference="3" description="A magnetometer sample is present" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="mag_seq" valueReference="4" description="Magnetometer sample counter from the sensors (0: not connected, new samples are told by a change of mag_b)" causality="input" variability="discrete">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="st_n" valueReference="5" description="Number of valid stars, 0..4" causality="input" variability="discrete">
      <Integer start="0" min="0" max="4"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="st_s[1,1]" valueReference="6" description="Measured star directions, body axes (row k = star k; unit vectors, the bound only keeps products finite)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="st_s[1,2]" valueReference="7" description="Measured star directions, body axes (row k = star k; unit vectors, the bound only keeps products finite)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="st_s[1,3]" valueReference="8" description="Measured star directions, body axes (row k = star k; unit vectors, the bound only keeps products finite)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="st_s[2,1]" valueReference="9" description="Measured star directions, body axes (row k = star k; unit vectors, the bound only keeps products finite)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="st_s[2,2]" valueReference="10" description="Measured star directions, body axes (row k = star k; unit vectors, the bound only keeps products finite)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="st_s[2,3]" valueReference="11" description="Measured star directions, body axes (row k = star k; unit vectors, the bound only keeps products finite)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="st_s[3,1]" valueReference="12" description="Measured star directions, body axes (row k = star k; unit vectors, the bound only keeps products finite)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="st_s[3,2]" valueReference="13" description="Measured star directions, body axes (row k = star k; unit vectors, the bound only keeps products finite)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="st_s[3,3]" valueReference="14" description="Measured star directions, body axes (row k = star k; unit vectors, the bound only keeps products finite)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="st_s[4,1]" valueReference="15" description="Measured star directions, body axes (row k = star k; unit vectors, the bound only keeps products finite)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="st_s[4,2]" valueReference="16" description="Measured star directions, body axes (row k = star k; unit vectors, the bound only keeps products finite)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="st_s[4,3]" valueReference="17" description="Measured star directions, body axes (row k = star k; unit vectors, the bound only keeps products finite)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="st_v[1,1]" valueReference="18" description="Catalogue directions of the same stars, inertial axes (unit vectors, the bound only keeps products finite)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="st_v[1,2]" valueReference="19" description="Catalogue directions of the same stars, inertial axes (unit vectors, the bound only keeps products finite)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="st_v[1,3]" valueReference="20" description="Catalogue directions of the same stars, inertial axes (unit vectors, the bound only keeps products finite)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="st_v[2,1]" valueReference="21" description="Catalogue directions of the same stars, inertial axes (unit vectors, the bound only keeps products finite)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="st_v[2,2]" valueReference="22" description="Catalogue directions of the same stars, inertial axes (unit vectors, the bound only keeps products finite)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="st_v[2,3]" valueReference="23" description="Catalogue directions of the same stars, inertial axes (unit vectors, the bound only keeps products finite)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="st_v[3,1]" valueReference="24" description="Catalogue directions of the same stars, inertial axes (unit vectors, the bound only keeps products finite)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="st_v[3,2]" valueReference="25" description="Catalogue directions of the same stars, inertial axes (unit vectors, the bound only keeps products finite)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="st_v[3,3]" valueReference="26" description="Catalogue directions of the same stars, inertial axes (unit vectors, the bound only keeps products finite)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="st_v[4,1]" valueReference="27" description="Catalogue directions of the same stars, inertial axes (unit vectors, the bound only keeps products finite)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="st_v[4,2]" valueReference="28" description="Catalogue directions of the same stars, inertial axes (unit vectors, the bound only keeps products finite)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="st_v[4,3]" valueReference="29" description="Catalogue directions of the same stars, inertial axes (unit vectors, the bound only keeps products finite)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="st_seq" valueReference="30" description="Star tracker update counter from the sensors (0: not connected, new sets are told by a change of st_s)" causality="input" variability="discrete">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="h_rw" valueReference="31" description="Wheel momentum from the tachometer (|value| &lt;= 1e7 N.m.s, 1e3 x the largest rw_h_max)" causality="input" variability="continuous">
      <Real start="0" unit="N.m.s" min="-10000000" max="10000000"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="r_N[1]" valueReference="32" description="Known position, inertial axes (ideal orbit knowledge)" causality="input" variability="continuous">
      <Real start="6878000" unit="m" displayUnit="km" min="-10000000000" max="10000000000"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="r_N[2]" valueReference="33" description="Known position, inertial axes (ideal orbit knowledge)" causality="input" variability="continuous">
      <Real start="0" unit="m" displayUnit="km" min="-10000000000" max="10000000000"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="r_N[3]" valueReference="34" description="Known position, inertial axes (ideal orbit knowledge)" causality="input" variability="continuous">
      <Real start="0" unit="m" displayUnit="km" min="-10000000000" max="10000000000"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="m_cmd[1]" valueReference="35" description="Commanded magnetorquer dipole, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="A.m2"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="m_cmd[2]" valueReference="36" description="Commanded magnetorquer dipole, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="A.m2"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="m_cmd[3]" valueReference="37" description="Commanded magnetorquer dipole, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="A.m2"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="rw_torque_cmd" valueReference="38" description="Commanded torque on the wheel about +Z_B (the body feels the opposite)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m" displayUnit="mN.m"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="mode" valueReference="39" description="1 DETUMBLE, 2 POINTING" causality="output" variability="discrete" initial="calculated">
      <Integer min="1" max="2"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="A_BN_est[1,1]" valueReference="40" description="MEKF attitude estimate" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="A_BN_est[1,2]" valueReference="41" description="MEKF attitude estimate" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="A_BN_est[1,3]" valueReference="42" description="MEKF attitude estimate" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="A_BN_est[2,1]" valueReference="43" description="MEKF attitude estimate" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="A_BN_est[2,2]" valueReference="44" description="MEKF attitude estimate" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="A_BN_est[2,3]" valueReference="45" description="MEKF attitude estimate" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="A_BN_est[3,1]" valueReference="46" description="MEKF attitude estimate" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="A_BN_est[3,2]" valueReference="47" description="MEKF attitude estimate" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="A_BN_est[3,3]" valueReference="48" description="MEKF attitude estimate" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="omega_BN_B_est[1]" valueReference="49" description="MEKF rate estimate, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="omega_BN_B_est[2]" valueReference="50" description="MEKF rate estimate, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="omega_BN_B_est[3]" valueReference="51" description="MEKF rate estimate, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="A_BN_qm[1,1]" valueReference="52" description="q-method solution of the latest star set" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="A_BN_qm[1,2]" valueReference="53" description="q-method solution of the latest star set" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="A_BN_qm[1,3]" valueReference="54" description="q-method solution of the latest star set" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="A_BN_qm[2,1]" valueReference="55" description="q-method solution of the latest star set" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="A_BN_qm[2,2]" valueReference="56" description="q-method solution of the latest star set" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="A_BN_qm[2,3]" valueReference="57" description="q-method solution of the latest star set" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="A_BN_qm[3,1]" valueReference="58" description="q-method solution of the latest star set" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="A_BN_qm[3,2]" valueReference="59" description="q-method solution of the latest star set" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="A_BN_qm[3,3]" valueReference="60" description="q-method solution of the latest star set" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="qm_valid" valueReference="61" description="The latest star set gave a q-method solution (&gt;= 2 non-parallel stars)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="mekf_initialised" valueReference="62" description="The MEKF has been initialised from the q-method" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="P_diag[1]" valueReference="63" description="Diagonal of the MEKF covariance: attitude [rad^2] (1..3), rate [rad^2/s^2] (4..6)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="P_diag[2]" valueReference="64" description="Diagonal of the MEKF covariance: attitude [rad^2] (1..3), rate [rad^2/s^2] (4..6)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="P_diag[3]" valueReference="65" description="Diagonal of the MEKF covariance: attitude [rad^2] (1..3), rate [rad^2/s^2] (4..6)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="P_diag[4]" valueReference="66" description="Diagonal of the MEKF covariance: attitude [rad^2] (1..3), rate [rad^2/s^2] (4..6)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="P_diag[5]" valueReference="67" description="Diagonal of the MEKF covariance: attitude [rad^2] (1..3), rate [rad^2/s^2] (4..6)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="P_diag[6]" valueReference="68" description="Diagonal of the MEKF covariance: attitude [rad^2] (1..3), rate [rad^2/s^2] (4..6)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="tau_demand_B[1]" valueReference="69" description="Torque demanded of the actuators in POINTING" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m" displayUnit="mN.m"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="tau_demand_B[2]" valueReference="70" description="Torque demanded of the actuators in POINTING" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m" displayUnit="mN.m"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="tau_demand_B[3]" valueReference="71" description="Torque demanded of the actuators in POINTING" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m" displayUnit="mN.m"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="bdot_gain_used" valueReference="72" description="B-dot gain in use (the sizing formula when bdot_gain = 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m.s"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="momentum_dump" valueReference="73" description="POINTING is dumping the momentum of body + wheel before the slew (see pointing_unload_h)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="J[1,1]" valueReference="74" description="Inertia known onboard, body axes (|element| &lt;= 1e10: 100 x the ISS, keeps the eigenvalue check finite)" causality="parameter" variability="fixed" initial="exact">
      <Real start="62.46" unit="kg.m2" min="-10000000000" max="10000000000"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="J[1,2]" valueReference="75" description="Inertia known onboard, body axes (|element| &lt;= 1e10: 100 x the ISS, keeps the eigenvalue check finite)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="kg.m2" min="-10000000000" max="10000000000"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="J[1,3]" valueReference="76" description="Inertia known onboard, body axes (|element| &lt;= 1e10: 100 x the ISS, keeps the eigenvalue check finite)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="kg.m2" min="-10000000000" max="10000000000"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="J[2,1]" valueReference="77" description="Inertia known onboard, body axes (|element| &lt;= 1e10: 100 x the ISS, keeps the eigenvalue check finite)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="kg.m2" min="-10000000000" max="10000000000"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="J[2,2]" valueReference="78" description="Inertia known onboard, body axes (|element| &lt;= 1e10: 100 x the ISS, keeps the eigenvalue check finite)" causality="parameter" variability="fixed" initial="exact">
      <Real start="81.04" unit="kg.m2" min="-10000000000" max="10000000000"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="J[2,3]" valueReference="79" description="Inertia known onboard, body axes (|element| &lt;= 1e10: 100 x the ISS, keeps the eigenvalue check finite)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="kg.m2" min="-10000000000" max="10000000000"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="J[3,1]" valueReference="80" description="Inertia known onboard, body axes (|element| &lt;= 1e10: 100 x the ISS, keeps the eigenvalue check finite)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="kg.m2" min="-10000000000" max="10000000000"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="J[3,2]" valueReference="81" description="Inertia known onboard, body axes (|element| &lt;= 1e10: 100 x the ISS, keeps the eigenvalue check finite)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="kg.m2" min="-10000000000" max="10000000000"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="J[3,3]" valueReference="82" description="Inertia known onboard, body axes (|element| &lt;= 1e10: 100 x the ISS, keeps the eigenvalue check finite)" causality="parameter" variability="fixed" initial="exact">
      <Real start="62.45" unit="kg.m2" min="-10000000000" max="10000000000"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="A_BN_target[1,1]" valueReference="83" description="Target attitude (inertial pointing)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="A_BN_target[1,2]" valueReference="84" description="Target attitude (inertial pointing)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="A_BN_target[1,3]" valueReference="85" description="Target attitude (inertial pointing)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="A_BN_target[2,1]" valueReference="86" description="Target attitude (inertial pointing)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="A_BN_target[2,2]" valueReference="87" description="Target attitude (inertial pointing)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="A_BN_target[2,3]" valueReference="88" description="Target attitude (inertial pointing)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="A_BN_target[3,1]" valueReference="89" description="Target attitude (inertial pointing)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="A_BN_target[3,2]" valueReference="90" description="Target attitude (inertial pointing)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="A_BN_target[3,3]" valueReference="91" description="Target attitude (inertial pointing)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="bdot_gain" valueReference="92" description="Gain k of m = -(k/|b|) d(b/|b|)/dt; 0 selects k = 4 pi/T_orb (1 + sin xi_m) J_min" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="N.m.s" min="0" max="10000000000"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="bdot_tau" valueReference="93" description="Time constant of the filtered derivative s/(tau s + 1)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.5" unit="s" min="0" max="10000"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="bdot_rate_estimate" valueReference="94" description="Once the MEKF rate has converged the B-dot takes d(b/|b|)/dt = (b/|b|) x (J omega_est)/J_min, not the filtered derivative (which also holds the field&apos;s own turn along the orbit); false = the filtered derivative throughout" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="detumble_wheel_gain" valueReference="95" description="Wheel-assisted detumbling: in DETUMBLE the wheel torque is k_w omega_z,est (the body feels -k_w omega_z), once the MEKF rate 3 sigma &lt; mekf_converged_rate; 0 = wheel idle (plain B-dot)" causality="parameter" variability="fixed" initial="exact">
      <Real start="5" unit="N.m.s/rad" min="0" max="10000000000"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="detumble_wheel_h_max" valueReference="96" description="Momentum budget of the wheel assist in DETUMBLE: it never drives |h_rw| beyond this (&lt;= rw_h_max)" causality="parameter" variability="fixed" initial="exact">
      <Real start="4" unit="N.m.s" min="0" max="10000"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="detumble_assist_h[1]" valueReference="97" description="(H0, H1): the assist gets detumble_wheel_h_max * clamp((H - H0)/(H1 - H0), 0, 1) of the system momentum H at the first converged rate" causality="parameter" variability="fixed" initial="exact">
      <Real start="8" unit="N.m.s" min="0" max="1000000000000"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="detumble_assist_h[2]" valueReference="98" description="(H0, H1): the assist gets detumble_wheel_h_max * clamp((H - H0)/(H1 - H0), 0, 1) of the system momentum H at the first converged rate" causality="parameter" variability="fixed" initial="exact">
      <Real start="12" unit="N.m.s" min="0" max="1000000000000"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="detumble_assist_t[1]" valueReference="99" description="(t0, t1): a detumbling still going on after t0 gets at least detumble_wheel_h_max * clamp((tau - t0)/(t1 - t0), 0, 1) of its duration tau (the momentum left is parked in the wheel so that POINTING starts)" causality="parameter" variability="fixed" initial="exact">
      <Real start="9000" unit="s" min="0" max="1000000000"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="detumble_assist_t[2]" valueReference="100" description="(t0, t1): a detumbling still going on after t0 gets at least detumble_wheel_h_max * clamp((tau - t0)/(t1 - t0), 0, 1) of its duration tau (the momentum left is parked in the wheel so that POINTING starts)" causality="parameter" variability="fixed" initial="exact">
      <Real start="10000" unit="s" min="0" max="1000000000"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="kp[1]" valueReference="101" description="PD proportional gains (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.04" unit="N.m/rad" max="10000000000"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="kp[2]" valueReference="102" description="PD proportional gains (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.04" unit="N.m/rad" max="10000000000"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="kp[3]" valueReference="103" description="PD proportional gains (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.16" unit="N.m/rad" max="10000000000"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="kd[1]" valueReference="104" description="PD derivative gains (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real start="3.3" unit="N.m.s/rad" max="10000000000"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="kd[2]" valueReference="105" description="PD derivative gains (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real start="3.3" unit="N.m.s/rad" max="10000000000"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="kd[3]" valueReference="106" description="PD derivative gains (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real start="6" unit="N.m.s/rad" max="10000000000"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="pointing_rate_limit[1]" valueReference="107" description="Slew-rate limit of the PD for large errors" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.002" unit="rad/s" displayUnit="deg/s" min="0" max="10"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="pointing_rate_limit[2]" valueReference="108" description="Slew-rate limit of the PD for large errors" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.002" unit="rad/s" displayUnit="deg/s" min="0" max="10"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="pointing_rate_limit[3]" valueReference="109" description="Slew-rate limit of the PD for large errors" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.005" unit="rad/s" displayUnit="deg/s" min="0" max="10"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable name="slew_accel[1]" valueReference="110" description="Deceleration the slew plans with: the rate command stays below sqrt(2 a |theta|) per axis" causality="parameter" variability="fixed" initial="exact">
      <Real start="3e-6" unit="rad/s2" min="0" max="10"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable name="slew_accel[2]" valueReference="111" description="Deceleration the slew plans with: the rate command stays below sqrt(2 a |theta|) per axis" causality="parameter" variability="fixed" initial="exact">
      <Real start="3e-6" unit="rad/s2" min="0" max="10"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable name="slew_accel[3]" valueReference="112" description="Deceleration the slew plans with: the rate command stays below sqrt(2 a |theta|) per axis" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0001" unit="rad/s2" min="0" max="10"/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable name="ff_gravity_gradient" valueReference="113" description="Feed forward the modelled gravity-gradient torque in POINTING" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable name="ff_gyroscopic" valueReference="114" description="Feed forward the gyroscopic torque w x (J w + h z) in POINTING" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable name="handover_rate" valueReference="115" description="DETUMBLE -&gt; POINTING threshold on the estimated rate" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.005" unit="rad/s" displayUnit="deg/s" min="0" max="10"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable name="handover_dwell" valueReference="116" description="Time the estimated rate must stay below handover_rate" causality="parameter" variability="fixed" initial="exact">
      <Real start="30" unit="s" min="0" max="1000000"/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable name="pointing_exit_rate" valueReference="117" description="POINTING -&gt; DETUMBLE fallback when the estimated rate exceeds it" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.05" unit="rad/s" displayUnit="deg/s" min="0" max="100"/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable name="mtq_max" valueReference="118" description="Magnetorquer limit known onboard, per axis" causality="parameter" variability="fixed" initial="exact">
      <Real start="30" unit="A.m2" min="0" max="1000"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable name="rw_torque_max" valueReference="119" description="Wheel torque limit known onboard" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0265" unit="N.m" displayUnit="mN.m" min="0" max="1000"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable name="rw_h_max" valueReference="120" description="Wheel momentum limit known onboard" causality="parameter" variability="fixed" initial="exact">
      <Real start="18" unit="N.m.s" min="0" max="10000"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable name="unload_gain" valueReference="121" description="Magnetic unloading gain k_u of -k_u (h_rw - h_target)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.002" unit="1/s" min="0" max="1000"/>
    </ScalarVariable>
    <!-- index 123 -->
    <ScalarVariable name="unload_h_target" valueReference="122" description="Wheel momentum the unloading drives to" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="N.m.s" min="-5000" max="5000"/>
    </ScalarVariable>
    <!-- index 124 -->
    <ScalarVariable name="alloc_wheel_weight" valueReference="123" description="Weight of the unloading wish against an exact body torque in the allocation" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0001" unit="1" min="0" max="1000000000"/>
    </ScalarVariable>
    <!-- index 125 -->
    <ScalarVariable name="slew_angle" valueReference="124" description="POINTING slews (allocation weight alloc_slew_weight) from an attitude error above this until it is below half of it" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.17453292519943295" unit="rad" displayUnit="deg" min="0" max="3.141592653589793"/>
    </ScalarVariable>
    <!-- index 126 -->
    <ScalarVariable name="alloc_slew_weight" valueReference="125" description="Allocation weight of the unloading wish during the slew (above alloc_wheel_weight: the wheel gathers less momentum)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.001" unit="1" min="0" max="1000000000"/>
    </ScalarVariable>
    <!-- index 127 -->
    <ScalarVariable name="slew_gyro_torque" valueReference="126" description="Gyroscopic torque |h_rw| w_xy the slew may ask of the magnetorquers: the X/Y rate command stays below this / |h_rw| (0: off)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0003" unit="N.m" min="0" max="1000"/>
    </ScalarVariable>
    <!-- index 128 -->
    <ScalarVariable name="pointing_unload_h" valueReference="127" description="If |h_rw - unload_h_target| exceeds this at the handover, POINTING first dumps the momentum of body + wheel (cross-product law, gain unload_gain) and slews once it is below this; &gt;= rw_h_max disables" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.3" unit="N.m.s" min="0" max="1000000000000"/>
    </ScalarVariable>
    <!-- index 129 -->
    <ScalarVariable name="orbit_a" valueReference="128" description="Semi-major axis known onboard (B-dot sizing formula)" causality="parameter" variability="fixed" initial="exact">
      <Real start="6878000" unit="m" displayUnit="km" min="6378137" max="1000000000"/>
    </ScalarVariable>
    <!-- index 130 -->
    <ScalarVariable name="orbit_i" valueReference="129" description="Inclination known onboard (B-dot sizing formula)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.6981317007977318" unit="rad" displayUnit="deg" min="0" max="3.141592653589793"/>
    </ScalarVariable>
    <!-- index 131 -->
    <ScalarVariable name="field_model" valueReference="130" description="Onboard field model: 0 aligned dipole, 1 tilted dipole on the rotating Earth (earth_orientation), 2 IGRF-14 to field_degree at the date epoch_jd, fixed to the Earth (the plant&apos;s codes)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="2" min="0" max="2"/>
    </ScalarVariable>
    <!-- index 132 -->
    <ScalarVariable name="field_g10" valueReference="131" description="Onboard dipole coefficient g10 (|value| &lt;= 1e6 nT, 30 x the Earth&apos;s)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-29404.8" unit="nT" min="-1000000" max="1000000"/>
    </ScalarVariable>
    <!-- index 133 -->
    <ScalarVariable name="field_g11" valueReference="132" description="Onboard dipole coefficient g11 (|value| &lt;= 1e6 nT, 30 x the Earth&apos;s)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-1450.9" unit="nT" min="-1000000" max="1000000"/>
    </ScalarVariable>
    <!-- index 134 -->
    <ScalarVariable name="field_h11" valueReference="133" description="Onboard dipole coefficient h11 (|value| &lt;= 1e6 nT, 30 x the Earth&apos;s)" causality="parameter" variability="fixed" initial="exact">
      <Real start="4652.5" unit="nT" min="-1000000" max="1000000"/>
    </ScalarVariable>
    <!-- index 135 -->
    <ScalarVariable name="st_sigma" valueReference="134" description="Per-star 1 sigma noise assumed by the q-method and the MEKF" causality="parameter" variability="fixed" initial="exact">
      <Real start="4.84813681109536e-5" unit="rad" displayUnit="arcsec" min="0" max="0.1"/>
    </ScalarVariable>
    <!-- index 136 -->
    <ScalarVariable name="mag_sigma" valueReference="135" description="1 sigma magnetometer error per axis assumed by the MEKF (noise, bias, misalignment, model error)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1e-6" unit="T" displayUnit="nT" min="0" max="0.01"/>
    </ScalarVariable>
    <!-- index 137 -->
    <ScalarVariable name="mekf_use_mag" valueReference="136" description="The MEKF takes magnetometer updates" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 138 -->
    <ScalarVariable name="mekf_q_att" valueReference="137" description="MEKF attitude random-walk spectral density [rad^2/s] (&gt; 0, &lt;= 1: a radian per root second, 1e14 x the default)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1e-14" unit="1" min="0" max="1"/>
    </ScalarVariable>
    <!-- index 139 -->
    <ScalarVariable name="mekf_q_rate" valueReference="138" description="MEKF unmodelled angular-acceleration spectral density [rad^2/s^3] (&gt; 0, &lt;= 1, 1e13 x the default; 1e15 gave NaN)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1e-13" unit="1" min="0" max="1"/>
    </ScalarVariable>
    <!-- index 140 -->
    <ScalarVariable name="mekf_p0_att" valueReference="139" description="MEKF initial 1 sigma attitude error per axis (&gt; 0, &lt;= pi)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.01" unit="rad" displayUnit="deg" min="0" max="3.141592653589793"/>
    </ScalarVariable>
    <!-- index 141 -->
    <ScalarVariable name="mekf_p0_rate" valueReference="140" description="MEKF initial 1 sigma rate error per axis (&gt; 0, &lt;= 100 rad/s, 5 x the plant&apos;s largest initial rate)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.2" unit="rad/s" displayUnit="deg/s" min="0" max="100"/>
    </ScalarVariable>
    <!-- index 142 -->
    <ScalarVariable name="mekf_gravity_gradient" valueReference="141" description="Include the gravity-gradient torque in the MEKF model" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 143 -->
    <ScalarVariable name="mekf_inertia_sigma" valueReference="142" description="Relative 1 sigma of the inertia the MEKF knows: adds (sigma |omega|^2)^2 * 0.2 s to mekf_q_rate (the acceleration error of a wrong inertia)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.05" unit="1" min="0" max="1"/>
    </ScalarVariable>
    <!-- index 144 -->
    <ScalarVariable name="mekf_converged_att" valueReference="143" description="Handover needs the MEKF 3 sigma attitude below this" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.001" unit="rad" displayUnit="deg" min="0" max="3.141592653589793"/>
    </ScalarVariable>
    <!-- index 145 -->
    <ScalarVariable name="mekf_converged_rate" valueReference="144" description="Handover needs the MEKF 3 sigma rate below this" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.001" unit="rad/s" displayUnit="deg/s" min="0" max="100"/>
    </ScalarVariable>
    <!-- index 146 -->
    <ScalarVariable name="mekf_reinit_angle" valueReference="145" description="Re-initialise the MEKF when it disagrees with the q-method by more than this on 3 star sets" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.05" unit="rad" displayUnit="deg" min="0" max="3.141592653589793"/>
    </ScalarVariable>
    <!-- index 147 -->
    <ScalarVariable name="epoch_jd" valueReference="146" description="Onboard copy of the plant&apos;s epoch_jd: Julian date (UTC) of t = 0 (1900-01-01 to 2100-01-01; IGRF-14: 1900 to 2035, a warning after 2030); defaults to the plant&apos;s" causality="parameter" variability="fixed" initial="exact">
      <Real start="2461034.5" unit="d" min="2415020.5" max="2488069.5"/>
    </ScalarVariable>
    <!-- index 148 -->
    <ScalarVariable name="earth_orientation" valueReference="147" description="Onboard copy of the plant&apos;s earth_orientation: 0 the seed&apos;s Earth (uniform rotation about Z_N), 1 IERS (IAU 2006/2000A, no UT1 - UTC or polar motion onboard); defaults to the plant&apos;s" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1" min="0" max="1"/>
    </ScalarVariable>
    <!-- index 149 -->
    <ScalarVariable name="field_degree" valueReference="148" description="Onboard copy of the plant&apos;s field_degree: IGRF degree, 1 to 13 (field_model = 2)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="13" min="1" max="13"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies=""/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies=""/>
      <Unknown index="70" dependencies=""/>
      <Unknown index="71" dependencies=""/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="36" dependencies="1 2 3 4 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 32 33 34 35 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="37" dependencies="1 2 3 4 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 32 33 34 35 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="38" dependencies="1 2 3 4 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 32 33 34 35 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="39" dependencies="1 2 3 4 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 32 33 34 35 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="40" dependencies="1 2 3 4 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 33 34 35 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="41" dependencies="1 2 3 4 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 33 34 35 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="42" dependencies="1 2 3 4 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 33 34 35 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="43" dependencies="1 2 3 4 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 33 34 35 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="44" dependencies="1 2 3 4 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 33 34 35 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="45" dependencies="1 2 3 4 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 33 34 35 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="46" dependencies="1 2 3 4 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 33 34 35 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="47" dependencies="1 2 3 4 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 33 34 35 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="48" dependencies="1 2 3 4 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 33 34 35 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="49" dependencies="1 2 3 4 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 33 34 35 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="50" dependencies="75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="51" dependencies="75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="52" dependencies="75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="53" dependencies="6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="54" dependencies="6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="55" dependencies="6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="56" dependencies="6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="57" dependencies="6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="58" dependencies="6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="59" dependencies="6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="60" dependencies="6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="61" dependencies="6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="62" dependencies="6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="63" dependencies="6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="64" dependencies="1 2 3 4 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 33 34 35 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="65" dependencies="1 2 3 4 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 33 34 35 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="66" dependencies="1 2 3 4 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 33 34 35 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="67" dependencies="1 2 3 4 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 33 34 35 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="68" dependencies="1 2 3 4 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 33 34 35 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="69" dependencies="1 2 3 4 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 33 34 35 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="70" dependencies="1 2 3 4 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 32 33 34 35 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="71" dependencies="1 2 3 4 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 32 33 34 35 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="72" dependencies="1 2 3 4 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 32 33 34 35 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="73" dependencies="75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
      <Unknown index="74" dependencies="1 2 3 4 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 32 33 34 35 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134 135 136 137 138 139 140 141 142 143 144 145 146 147 148 149"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
