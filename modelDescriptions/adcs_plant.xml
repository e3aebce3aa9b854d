<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="adcs_plant" guid="{44c4c627-97fc-5e7a-a448-bc3cdcbadfd6}" description="Spacecraft ADCS plant: rigid body with one reaction wheel, DCM kinematics, Kepler, J2 or SGP4 orbit, dipole or IGRF-14 geomagnetic field, seed or IERS Earth, Sun, Moon and eclipse, gravity gradient, residual dipole, three magnetorquers" version="0.1.0" generationTool="adcs_fmi2 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="adcs_plant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="km" factor="0.001"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="km/s" factor="0.001"/>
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
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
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
    <ScalarVariable name="m_cmd[1]" valueReference="0" description="Commanded magnetorquer dipole, body axes (saturated per axis to mtq_max, so any finite value is harmless; the bound only flags a wiring or unit error)" causality="input" variability="continuous">
      <Real start="0" unit="A.m2" min="-100000000" max="100000000"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="m_cmd[2]" valueReference="1" description="Commanded magnetorquer dipole, body axes (saturated per axis to mtq_max, so any finite value is harmless; the bound only flags a wiring or unit error)" causality="input" variability="continuous">
      <Real start="0" unit="A.m2" min="-100000000" max="100000000"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="m_cmd[3]" valueReference="2" description="Commanded magnetorquer dipole, body axes (saturated per axis to mtq_max, so any finite value is harmless; the bound only flags a wiring or unit error)" causality="input" variability="continuous">
      <Real start="0" unit="A.m2" min="-100000000" max="100000000"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="rw_torque_cmd" valueReference="3" description="Commanded torque on the wheel about +Z_B (the body feels the opposite; clamped to rw_torque_max, the bound is 10 x its largest)" causality="input" variability="continuous">
      <Real start="0" unit="N.m" displayUnit="mN.m" min="-10000" max="10000"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="A_BN[1,1]" valueReference="4" description="Attitude DCM, v_B = A_BN v_N" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="A_BN[1,2]" valueReference="5" description="Attitude DCM, v_B = A_BN v_N" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="A_BN[1,3]" valueReference="6" description="Attitude DCM, v_B = A_BN v_N" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="A_BN[2,1]" valueReference="7" description="Attitude DCM, v_B = A_BN v_N" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="A_BN[2,2]" valueReference="8" description="Attitude DCM, v_B = A_BN v_N" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="A_BN[2,3]" valueReference="9" description="Attitude DCM, v_B = A_BN v_N" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="A_BN[3,1]" valueReference="10" description="Attitude DCM, v_B = A_BN v_N" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="A_BN[3,2]" valueReference="11" description="Attitude DCM, v_B = A_BN v_N" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="A_BN[3,3]" valueReference="12" description="Attitude DCM, v_B = A_BN v_N" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="omega_BN_B[1]" valueReference="13" description="Body rate relative to N, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="omega_BN_B[2]" valueReference="14" description="Body rate relative to N, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="omega_BN_B[3]" valueReference="15" description="Body rate relative to N, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="r_N[1]" valueReference="16" description="Position, inertial axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="km"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="r_N[2]" valueReference="17" description="Position, inertial axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="km"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="r_N[3]" valueReference="18" description="Position, inertial axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="km"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="v_N[1]" valueReference="19" description="Velocity, inertial axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="v_N[2]" valueReference="20" description="Velocity, inertial axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="v_N[3]" valueReference="21" description="Velocity, inertial axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="b_B[1]" valueReference="22" description="True geomagnetic field, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="T" displayUnit="nT"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="b_B[2]" valueReference="23" description="True geomagnetic field, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="T" displayUnit="nT"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="b_B[3]" valueReference="24" description="True geomagnetic field, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="T" displayUnit="nT"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="b_N[1]" valueReference="25" description="True geomagnetic field, inertial axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="T" displayUnit="nT"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="b_N[2]" valueReference="26" description="True geomagnetic field, inertial axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="T" displayUnit="nT"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="b_N[3]" valueReference="27" description="True geomagnetic field, inertial axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="T" displayUnit="nT"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="h_rw" valueReference="28" description="Wheel angular momentum relative to the body, about +Z_B" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m.s"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="m_applied[1]" valueReference="29" description="Magnetorquer dipole after per-axis saturation, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="A.m2"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="m_applied[2]" valueReference="30" description="Magnetorquer dipole after per-axis saturation, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="A.m2"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="m_applied[3]" valueReference="31" description="Magnetorquer dipole after per-axis saturation, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="A.m2"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="rw_torque_applied" valueReference="32" description="Wheel torque after the torque, momentum and speed limits" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m" displayUnit="mN.m"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="tau_gg_B[1]" valueReference="33" description="Gravity-gradient torque, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="tau_gg_B[2]" valueReference="34" description="Gravity-gradient torque, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="tau_gg_B[3]" valueReference="35" description="Gravity-gradient torque, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="tau_res_B[1]" valueReference="36" description="Residual-dipole torque, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="tau_res_B[2]" valueReference="37" description="Residual-dipole torque, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="tau_res_B[3]" valueReference="38" description="Residual-dipole torque, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="tau_mtq_B[1]" valueReference="39" description="Magnetorquer torque, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="tau_mtq_B[2]" valueReference="40" description="Magnetorquer torque, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="tau_mtq_B[3]" valueReference="41" description="Magnetorquer torque, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="H_N[1]" valueReference="42" description="Total angular momentum (body + wheel), inertial axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m.s"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="H_N[2]" valueReference="43" description="Total angular momentum (body + wheel), inertial axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m.s"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="H_N[3]" valueReference="44" description="Total angular momentum (body + wheel), inertial axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m.s"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="E_kin" valueReference="45" description="Rotational kinetic energy of body and wheel" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="J[1,1]" valueReference="46" description="Inertia in body axes; must be symmetric positive definite and satisfy the triangle inequality (|element| &lt;= 1e10: 100 x the ISS, keeps the eigenvalue checks finite)" causality="parameter" variability="fixed" initial="exact">
      <Real start="62.46" unit="kg.m2" min="-10000000000" max="10000000000"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="J[1,2]" valueReference="47" description="Inertia in body axes; must be symmetric positive definite and satisfy the triangle inequality (|element| &lt;= 1e10: 100 x the ISS, keeps the eigenvalue checks finite)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="kg.m2" min="-10000000000" max="10000000000"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="J[1,3]" valueReference="48" description="Inertia in body axes; must be symmetric positive definite and satisfy the triangle inequality (|element| &lt;= 1e10: 100 x the ISS, keeps the eigenvalue checks finite)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="kg.m2" min="-10000000000" max="10000000000"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="J[2,1]" valueReference="49" description="Inertia in body axes; must be symmetric positive definite and satisfy the triangle inequality (|element| &lt;= 1e10: 100 x the ISS, keeps the eigenvalue checks finite)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="kg.m2" min="-10000000000" max="10000000000"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="J[2,2]" valueReference="50" description="Inertia in body axes; must be symmetric positive definite and satisfy the triangle inequality (|element| &lt;= 1e10: 100 x the ISS, keeps the eigenvalue checks finite)" causality="parameter" variability="fixed" initial="exact">
      <Real start="81.04" unit="kg.m2" min="-10000000000" max="10000000000"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="J[2,3]" valueReference="51" description="Inertia in body axes; must be symmetric positive definite and satisfy the triangle inequality (|element| &lt;= 1e10: 100 x the ISS, keeps the eigenvalue checks finite)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="kg.m2" min="-10000000000" max="10000000000"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="J[3,1]" valueReference="52" description="Inertia in body axes; must be symmetric positive definite and satisfy the triangle inequality (|element| &lt;= 1e10: 100 x the ISS, keeps the eigenvalue checks finite)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="kg.m2" min="-10000000000" max="10000000000"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="J[3,2]" valueReference="53" description="Inertia in body axes; must be symmetric positive definite and satisfy the triangle inequality (|element| &lt;= 1e10: 100 x the ISS, keeps the eigenvalue checks finite)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="kg.m2" min="-10000000000" max="10000000000"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="J[3,3]" valueReference="54" description="Inertia in body axes; must be symmetric positive definite and satisfy the triangle inequality (|element| &lt;= 1e10: 100 x the ISS, keeps the eigenvalue checks finite)" causality="parameter" variability="fixed" initial="exact">
      <Real start="62.45" unit="kg.m2" min="-10000000000" max="10000000000"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="orbit_a" valueReference="55" description="Semi-major axis (above the Earth radius; at most 1e6 km, beyond the Moon)" causality="parameter" variability="fixed" initial="exact">
      <Real start="6878000" unit="m" displayUnit="km" min="6378137" max="1000000000"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="orbit_e" valueReference="56" description="Eccentricity; refused if not in [0, 1) or if the perigee is below the Earth&apos;s surface" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.02" unit="1" min="0"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="orbit_i" valueReference="57" description="Inclination, 0 to pi" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.6981317007977318" unit="rad" displayUnit="deg" min="0" max="3.141592653589793"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="orbit_raan" valueReference="58" description="Right ascension of the ascending node (within two turns either way: catches degrees given as radians)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" displayUnit="deg" min="-12.566370614359172" max="12.566370614359172"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="orbit_argp" valueReference="59" description="Argument of perigee (within two turns either way)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" displayUnit="deg" min="-12.566370614359172" max="12.566370614359172"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="orbit_nu0" valueReference="60" description="True anomaly at t = 0 (within two turns either way)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" displayUnit="deg" min="-12.566370614359172" max="12.566370614359172"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="omega0_BN_B[1]" valueReference="61" description="Initial body rate, body axes (per axis &lt;= 20 rad/s, 190 rpm; and |omega0| h_max_internal &lt;= 1 rad, what one RK4 step follows)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.08" unit="rad/s" displayUnit="deg/s" min="-20" max="20"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="omega0_BN_B[2]" valueReference="62" description="Initial body rate, body axes (per axis &lt;= 20 rad/s, 190 rpm; and |omega0| h_max_internal &lt;= 1 rad, what one RK4 step follows)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.08" unit="rad/s" displayUnit="deg/s" min="-20" max="20"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="omega0_BN_B[3]" valueReference="63" description="Initial body rate, body axes (per axis &lt;= 20 rad/s, 190 rpm; and |omega0| h_max_internal &lt;= 1 rad, what one RK4 step follows)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.08" unit="rad/s" displayUnit="deg/s" min="-20" max="20"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="A0_BN[1,1]" valueReference="64" description="Initial attitude DCM; must be orthonormal with det +1" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="A0_BN[1,2]" valueReference="65" description="Initial attitude DCM; must be orthonormal with det +1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="A0_BN[1,3]" valueReference="66" description="Initial attitude DCM; must be orthonormal with det +1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="A0_BN[2,1]" valueReference="67" description="Initial attitude DCM; must be orthonormal with det +1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="A0_BN[2,2]" valueReference="68" description="Initial attitude DCM; must be orthonormal with det +1" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="A0_BN[2,3]" valueReference="69" description="Initial attitude DCM; must be orthonormal with det +1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="A0_BN[3,1]" valueReference="70" description="Initial attitude DCM; must be orthonormal with det +1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="A0_BN[3,2]" valueReference="71" description="Initial attitude DCM; must be orthonormal with det +1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="A0_BN[3,3]" valueReference="72" description="Initial attitude DCM; must be orthonormal with det +1" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="h_rw0" valueReference="73" description="Initial wheel momentum (within the wheel&apos;s limit)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="N.m.s" min="-10000" max="10000"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="m_res_B[1]" valueReference="74" description="Residual spacecraft dipole, body axes (&lt;= 1e3 A.m2 per axis: beyond any spacecraft&apos;s magnetorquers)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.05" unit="A.m2" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="m_res_B[2]" valueReference="75" description="Residual spacecraft dipole, body axes (&lt;= 1e3 A.m2 per axis: beyond any spacecraft&apos;s magnetorquers)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.05" unit="A.m2" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="m_res_B[3]" valueReference="76" description="Residual spacecraft dipole, body axes (&lt;= 1e3 A.m2 per axis: beyond any spacecraft&apos;s magnetorquers)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.1" unit="A.m2" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="field_model" valueReference="77" description="0: aligned dipole along -Z_N, not rotating; 1: tilted dipole fixed to the rotating Earth; 2: IGRF-14 to field_degree at the epoch&apos;s date, fixed to the Earth" causality="parameter" variability="fixed" initial="exact">
      <Integer start="2" min="0" max="2"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="field_g10" valueReference="78" description="Dipole Gauss coefficient g10 (IGRF-13, 2020; |value| &lt;= 1e6 nT, 30 x the Earth&apos;s)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-29404.8" unit="nT" min="-1000000" max="1000000"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="field_g11" valueReference="79" description="Dipole Gauss coefficient g11 (IGRF-13, 2020; |value| &lt;= 1e6 nT)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-1450.9" unit="nT" min="-1000000" max="1000000"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="field_h11" valueReference="80" description="Dipole Gauss coefficient h11 (IGRF-13, 2020; |value| &lt;= 1e6 nT)" causality="parameter" variability="fixed" initial="exact">
      <Real start="4652.5" unit="nT" min="-1000000" max="1000000"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="gravity_gradient" valueReference="81" description="Gravity-gradient torque on" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="residual_dipole" valueReference="82" description="Residual-dipole torque on" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="mtq_max" valueReference="83" description="Magnetorquer saturation, per axis (&gt; 0; &lt;= 1e3 A.m2, beyond any magnetorquer)" causality="parameter" variability="fixed" initial="exact">
      <Real start="30" unit="A.m2" min="0" max="1000"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="rw_torque_max" valueReference="84" description="Wheel torque limit (&gt; 0; &lt;= 1e3 N.m, a large CMG&apos;s)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0265" unit="N.m" displayUnit="mN.m" min="0" max="1000"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="rw_h_max" valueReference="85" description="Wheel momentum limit (&gt; 0; &lt;= 1e4 N.m.s, twice an ISS CMG&apos;s)" causality="parameter" variability="fixed" initial="exact">
      <Real start="18" unit="N.m.s" min="0" max="10000"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="rw_speed_max" valueReference="86" description="Wheel speed limit (&gt; 0; &lt;= 1e4 rad/s, 95 000 rpm)" causality="parameter" variability="fixed" initial="exact">
      <Real start="418.87902047863906" unit="rad/s" displayUnit="rpm" min="0" max="10000"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="rw_inertia" valueReference="87" description="Wheel inertia about its axis (&gt; 0; &lt;= 1e3 kg.m2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.04297" unit="kg.m2" min="0" max="1000"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="h_max_internal" valueReference="88" description="Largest internal integration step (&gt;= 1e-6 s: a 1 s step then needs 1e6 RK4 steps, the most one step may take)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.1" unit="s" min="1e-6" max="100"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="sun_N[1]" valueReference="89" description="Unit vector from the spacecraft to the Sun, inertial (Meeus&apos; low-precision series, &lt; 0.01 deg)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="sun_N[2]" valueReference="90" description="Unit vector from the spacecraft to the Sun, inertial (Meeus&apos; low-precision series, &lt; 0.01 deg)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="sun_N[3]" valueReference="91" description="Unit vector from the spacecraft to the Sun, inertial (Meeus&apos; low-precision series, &lt; 0.01 deg)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="moon_N[1]" valueReference="92" description="Unit vector from the spacecraft to the Moon, inertial (Montenbruck &amp; Gill&apos;s series, &lt; 0.1 deg)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="moon_N[2]" valueReference="93" description="Unit vector from the spacecraft to the Moon, inertial (Montenbruck &amp; Gill&apos;s series, &lt; 0.1 deg)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="moon_N[3]" valueReference="94" description="Unit vector from the spacecraft to the Moon, inertial (Montenbruck &amp; Gill&apos;s series, &lt; 0.1 deg)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="illumination" valueReference="95" description="1 in sunlight, 0 in umbra, the visible fraction of the solar disc in penumbra (conical shadow of a spherical Earth)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="epoch_jd" valueReference="96" description="Julian date (UTC) of t = 0 (1900-01-01 to 2100-01-01; IGRF-14: 1900 to 2035, a warning after 2030)" causality="parameter" variability="fixed" initial="exact">
      <Real start="2461034.5" unit="d" min="2415020.5" max="2488069.5"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="earth_orientation" valueReference="97" description="0: the seed&apos;s Earth (aligned with N at t = 0, uniform rotation about Z_N); 1: IERS (IAU 2006/2000A precession-nutation, Earth rotation angle, polar motion)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1" min="0" max="1"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="dut1" valueReference="98" description="UT1 - UTC (IERS Earth)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="s" min="-1" max="1"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="polar_x" valueReference="99" description="Polar motion x_p (IERS Earth)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" displayUnit="arcsec" min="-1e-5" max="1e-5"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="polar_y" valueReference="100" description="Polar motion y_p (IERS Earth)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" displayUnit="arcsec" min="-1e-5" max="1e-5"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="field_degree" valueReference="101" description="IGRF degree, 1 to 13 (field_model = 2)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="13" min="1" max="13"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="orbit_model" valueReference="102" description="0: Kepler; 1: J2 (the elements at t = 0 osculating, integrated); 2: SGP4 from orbit_tle_line1/2" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0" min="0" max="2"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="orbit_j2" valueReference="103" description="J2 of the J2 orbit (orbit_model = 1)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.00108262668" unit="1" min="0" max="0.01"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="orbit_tle_line1" valueReference="104" description="Line 1 of the TLE flown by SGP4 (orbit_model = 2), 69 characters; empty: none" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="orbit_tle_line2" valueReference="105" description="Line 2 of the TLE flown by SGP4 (orbit_model = 2), 69 characters; empty: none" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="orbit_tle_max_age" valueReference="106" description="Largest |TLE epoch - epoch_jd| accepted (SGP4 degrades away from its epoch)" causality="parameter" variability="fixed" initial="exact">
      <Real start="30" unit="d" min="0" max="36525"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="field_unmodelled_sigma" valueReference="107" description="The field no model has (crustal, external): 1 sigma per axis of a seeded Gauss-Markov process added to the model&apos;s field; 0: none" causality="parameter" variability="fixed" initial="exact">
      <Real start="3e-8" unit="T" displayUnit="nT" min="0" max="1e-5"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="field_unmodelled_tau" valueReference="108" description="Correlation time of the unmodelled field" causality="parameter" variability="fixed" initial="exact">
      <Real start="600" unit="s" min="1" max="10000000"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="seed" valueReference="109" description="Seed of the unmodelled field; the same seed gives the same outputs bit for bit" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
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
      <Unknown index="90" dependencies=""/>
      <Unknown index="91" dependencies=""/>
      <Unknown index="92" dependencies=""/>
      <Unknown index="93" dependencies=""/>
      <Unknown index="94" dependencies=""/>
      <Unknown index="95" dependencies=""/>
      <Unknown index="96" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="6" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="7" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="8" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="9" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="10" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="11" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="12" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="13" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="14" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="15" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="16" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="17" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="18" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="19" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="20" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="21" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="22" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="23" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="24" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="25" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="26" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="27" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="28" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="29" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="30" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="31" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="32" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="33" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="34" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="35" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="36" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="37" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="38" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="39" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="40" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="41" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="42" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="43" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="44" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="45" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="46" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="90" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="91" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="92" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="93" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="94" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="95" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
      <Unknown index="96" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 97 98 99 100 101 102 103 104 105 106 107 108 109 110"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
