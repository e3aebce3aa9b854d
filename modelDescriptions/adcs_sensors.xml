<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="adcs_sensors" guid="{edb260d0-4f0a-52da-b68e-903f5b8734de}" description="ADCS sensors: fluxgate magnetometer with its full error model, and a vector-mode star tracker over the Hipparcos bright stars (V &lt;= 6.5) shipped in resources/, with a real head&apos;s Earth/Sun/Moon exclusion, occultation, rate limit, acquisition, aberration and quaternion output (st_ideal: the seed&apos;s)" version="0.1.0" generationTool="adcs_fmi2 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="adcs_sensors" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Unit name="T/rtHz">
      <BaseUnit/>
      <DisplayUnit name="pT/rtHz" factor="1000000000000"/>
    </Unit>
    <Unit name="T/rts">
      <BaseUnit/>
      <DisplayUnit name="nT/rts" factor="1000000000"/>
    </Unit>
    <Unit name="mag">
      <BaseUnit/>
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
    <ScalarVariable name="A_BN[1,1]" valueReference="0" description="True attitude from the plant, v_B = A_BN v_N (a rotation: |element| &lt;= 1)" causality="input" variability="continuous">
      <Real start="1" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="A_BN[1,2]" valueReference="1" description="True attitude from the plant, v_B = A_BN v_N (a rotation: |element| &lt;= 1)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="A_BN[1,3]" valueReference="2" description="True attitude from the plant, v_B = A_BN v_N (a rotation: |element| &lt;= 1)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="A_BN[2,1]" valueReference="3" description="True attitude from the plant, v_B = A_BN v_N (a rotation: |element| &lt;= 1)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="A_BN[2,2]" valueReference="4" description="True attitude from the plant, v_B = A_BN v_N (a rotation: |element| &lt;= 1)" causality="input" variability="continuous">
      <Real start="1" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="A_BN[2,3]" valueReference="5" description="True attitude from the plant, v_B = A_BN v_N (a rotation: |element| &lt;= 1)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="A_BN[3,1]" valueReference="6" description="True attitude from the plant, v_B = A_BN v_N (a rotation: |element| &lt;= 1)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="A_BN[3,2]" valueReference="7" description="True attitude from the plant, v_B = A_BN v_N (a rotation: |element| &lt;= 1)" causality="input" variability="continuous">
      <Real start="0" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="A_BN[3,3]" valueReference="8" description="True attitude from the plant, v_B = A_BN v_N (a rotation: |element| &lt;= 1)" causality="input" variability="continuous">
      <Real start="1" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="b_B[1]" valueReference="9" description="True geomagnetic field from the plant, body axes (|value| &lt;= 1e-2 T, 150 x the Earth&apos;s at its surface)" causality="input" variability="continuous">
      <Real start="2e-5" unit="T" displayUnit="nT" min="-0.01" max="0.01"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="b_B[2]" valueReference="10" description="True geomagnetic field from the plant, body axes (|value| &lt;= 1e-2 T, 150 x the Earth&apos;s at its surface)" causality="input" variability="continuous">
      <Real start="-1e-5" unit="T" displayUnit="nT" min="-0.01" max="0.01"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="b_B[3]" valueReference="11" description="True geomagnetic field from the plant, body axes (|value| &lt;= 1e-2 T, 150 x the Earth&apos;s at its surface)" causality="input" variability="continuous">
      <Real start="3e-5" unit="T" displayUnit="nT" min="-0.01" max="0.01"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="mag_b[1]" valueReference="12" description="Measured magnetic field, body axes (held between samples)" causality="output" variability="continuous" initial="calculated">
      <Real unit="T" displayUnit="nT"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="mag_b[2]" valueReference="13" description="Measured magnetic field, body axes (held between samples)" causality="output" variability="continuous" initial="calculated">
      <Real unit="T" displayUnit="nT"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="mag_b[3]" valueReference="14" description="Measured magnetic field, body axes (held between samples)" causality="output" variability="continuous" initial="calculated">
      <Real unit="T" displayUnit="nT"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="mag_valid" valueReference="15" description="A magnetometer sample is present" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="mag_seq" valueReference="16" description="Magnetometer sample counter: +1 at each new sample (lets an importer tell new samples from held ones)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="st_n" valueReference="17" description="Number of valid stars, 0..4" causality="output" variability="discrete" initial="calculated">
      <Integer min="0" max="4"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="st_s[1,1]" valueReference="18" description="Measured star directions, body axes; row k is star k (brightest first)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="st_s[1,2]" valueReference="19" description="Measured star directions, body axes; row k is star k (brightest first)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="st_s[1,3]" valueReference="20" description="Measured star directions, body axes; row k is star k (brightest first)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="st_s[2,1]" valueReference="21" description="Measured star directions, body axes; row k is star k (brightest first)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="st_s[2,2]" valueReference="22" description="Measured star directions, body axes; row k is star k (brightest first)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="st_s[2,3]" valueReference="23" description="Measured star directions, body axes; row k is star k (brightest first)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="st_s[3,1]" valueReference="24" description="Measured star directions, body axes; row k is star k (brightest first)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="st_s[3,2]" valueReference="25" description="Measured star directions, body axes; row k is star k (brightest first)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="st_s[3,3]" valueReference="26" description="Measured star directions, body axes; row k is star k (brightest first)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="st_s[4,1]" valueReference="27" description="Measured star directions, body axes; row k is star k (brightest first)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="st_s[4,2]" valueReference="28" description="Measured star directions, body axes; row k is star k (brightest first)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="st_s[4,3]" valueReference="29" description="Measured star directions, body axes; row k is star k (brightest first)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="st_v[1,1]" valueReference="30" description="Catalogue directions of the same stars, inertial axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="st_v[1,2]" valueReference="31" description="Catalogue directions of the same stars, inertial axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="st_v[1,3]" valueReference="32" description="Catalogue directions of the same stars, inertial axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="st_v[2,1]" valueReference="33" description="Catalogue directions of the same stars, inertial axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="st_v[2,2]" valueReference="34" description="Catalogue directions of the same stars, inertial axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="st_v[2,3]" valueReference="35" description="Catalogue directions of the same stars, inertial axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="st_v[3,1]" valueReference="36" description="Catalogue directions of the same stars, inertial axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="st_v[3,2]" valueReference="37" description="Catalogue directions of the same stars, inertial axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="st_v[3,3]" valueReference="38" description="Catalogue directions of the same stars, inertial axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="st_v[4,1]" valueReference="39" description="Catalogue directions of the same stars, inertial axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="st_v[4,2]" valueReference="40" description="Catalogue directions of the same stars, inertial axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="st_v[4,3]" valueReference="41" description="Catalogue directions of the same stars, inertial axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="st_id[1]" valueReference="42" description="Hipparcos catalogue number of each star (0 if none)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="st_id[2]" valueReference="43" description="Hipparcos catalogue number of each star (0 if none)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="st_id[3]" valueReference="44" description="Hipparcos catalogue number of each star (0 if none)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="st_id[4]" valueReference="45" description="Hipparcos catalogue number of each star (0 if none)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="st_vmag[1]" valueReference="46" description="Visual magnitude of each star" causality="output" variability="continuous" initial="calculated">
      <Real unit="mag"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="st_vmag[2]" valueReference="47" description="Visual magnitude of each star" causality="output" variability="continuous" initial="calculated">
      <Real unit="mag"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="st_vmag[3]" valueReference="48" description="Visual magnitude of each star" causality="output" variability="continuous" initial="calculated">
      <Real unit="mag"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="st_vmag[4]" valueReference="49" description="Visual magnitude of each star" causality="output" variability="continuous" initial="calculated">
      <Real unit="mag"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="st_seq" valueReference="50" description="Star tracker update counter: +1 at each new update" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="seed" valueReference="51" description="Random seed; the same seed gives the same outputs bit for bit" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="mag_period" valueReference="52" description="Magnetometer sample period" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.1" unit="s" min="1e-6" max="1000000"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="mag_noise_density" valueReference="53" description="White-noise density, one-sided (&lt;= 1 uT/rtHz, 2000 x the datasheet&apos;s)" causality="parameter" variability="fixed" initial="exact">
      <Real start="5e-10" unit="T/rtHz" displayUnit="pT/rtHz" min="0" max="1e-6"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="mag_resolution" valueReference="54" description="Quantisation step (0: no quantisation; otherwise &gt;= 1e-12 T, so that b/step stays finite, and &lt; mag_range)" causality="parameter" variability="fixed" initial="exact">
      <Real start="7.324e-9" unit="T" displayUnit="nT" min="0" max="0.01"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="mag_range" valueReference="55" description="Per-axis saturation (full scale; 100 nT to 1e-2 T: the non-linearity term (b/range)^2 stays finite)" causality="parameter" variability="fixed" initial="exact">
      <Real start="6e-5" unit="T" displayUnit="nT" min="1e-7" max="0.01"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="mag_misalignment[1]" valueReference="56" description="Sensor mounting misalignment, small rotation vector of the sensor frame relative to B" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0017453292519943296" unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="mag_misalignment[2]" valueReference="57" description="Sensor mounting misalignment, small rotation vector of the sensor frame relative to B" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.0017453292519943296" unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="mag_misalignment[3]" valueReference="58" description="Sensor mounting misalignment, small rotation vector of the sensor frame relative to B" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0017453292519943296" unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="mag_nonorthogonality[1]" valueReference="59" description="Non-orthogonality angles of the axis pairs xy, yz, zx (small angles)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.008726646259971648" unit="rad" displayUnit="deg" min="-0.1" max="0.1"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="mag_nonorthogonality[2]" valueReference="60" description="Non-orthogonality angles of the axis pairs xy, yz, zx (small angles)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.008726646259971648" unit="rad" displayUnit="deg" min="-0.1" max="0.1"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="mag_nonorthogonality[3]" valueReference="61" description="Non-orthogonality angles of the axis pairs xy, yz, zx (small angles)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.008726646259971648" unit="rad" displayUnit="deg" min="-0.1" max="0.1"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="mag_scale[1]" valueReference="62" description="Scale-factor error per axis (gain 1 + s)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.005" unit="1" min="-0.5" max="0.5"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="mag_scale[2]" valueReference="63" description="Scale-factor error per axis (gain 1 + s)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.003" unit="1" min="-0.5" max="0.5"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="mag_scale[3]" valueReference="64" description="Scale-factor error per axis (gain 1 + s)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.002" unit="1" min="-0.5" max="0.5"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="mag_scale_asymmetry[1]" valueReference="65" description="Scale-factor asymmetry per axis, (K+ - K-)/K" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.001" unit="1" min="-0.5" max="0.5"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="mag_scale_asymmetry[2]" valueReference="66" description="Scale-factor asymmetry per axis, (K+ - K-)/K" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.001" unit="1" min="-0.5" max="0.5"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="mag_scale_asymmetry[3]" valueReference="67" description="Scale-factor asymmetry per axis, (K+ - K-)/K" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.001" unit="1" min="-0.5" max="0.5"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="mag_scale_nonlinearity[1]" valueReference="68" description="Scale-factor non-linearity per axis, error at full scale as a fraction of full scale" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.00015" unit="1" min="-0.5" max="0.5"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="mag_scale_nonlinearity[2]" valueReference="69" description="Scale-factor non-linearity per axis, error at full scale as a fraction of full scale" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.00015" unit="1" min="-0.5" max="0.5"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="mag_scale_nonlinearity[3]" valueReference="70" description="Scale-factor non-linearity per axis, error at full scale as a fraction of full scale" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.00015" unit="1" min="-0.5" max="0.5"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="mag_bias0[1]" valueReference="71" description="Initial bias per axis (|value| &lt;= mag_range)" causality="parameter" variability="fixed" initial="exact">
      <Real start="5.0000000000000004e-8" unit="T" displayUnit="nT" min="-0.01" max="0.01"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="mag_bias0[2]" valueReference="72" description="Initial bias per axis (|value| &lt;= mag_range)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-3.0000000000000004e-8" unit="T" displayUnit="nT" min="-0.01" max="0.01"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="mag_bias0[3]" valueReference="73" description="Initial bias per axis (|value| &lt;= mag_range)" causality="parameter" variability="fixed" initial="exact">
      <Real start="2e-8" unit="T" displayUnit="nT" min="-0.01" max="0.01"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="mag_bias_random_walk" valueReference="74" description="Bias random-walk coefficient (&lt;= 1 uT/rts, 5e4 x the default: the bias stays finite over any run)" causality="parameter" variability="fixed" initial="exact">
      <Real start="2.0000000000000002e-11" unit="T/rts" displayUnit="nT/rts" min="0" max="1e-6"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="mag_pink_noise" valueReference="75" description="Pink (1/f) noise coefficient h, one-sided PSD h^2/f (&lt;= 1 uT, 1e4 x the default)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.0000000000000002e-10" unit="T" displayUnit="nT" min="0" max="1e-6"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="st_period" valueReference="76" description="Star tracker update period" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.2" unit="s" min="1e-6" max="1000000"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="st_fov" valueReference="77" description="Field of view, full cone angle (&gt; 0, &lt;= pi)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.0471975511965976" unit="rad" displayUnit="deg" min="0" max="3.141592653589793"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="st_sigma" valueReference="78" description="Per-star noise, 1 sigma per cross axis (&lt;= 0.1 rad: the small-rotation model)" causality="parameter" variability="fixed" initial="exact">
      <Real start="4.8481368110953604e-5" unit="rad" displayUnit="arcsec" min="0" max="0.1"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="st_vmag_limit" valueReference="79" description="Faintest star kept" causality="parameter" variability="fixed" initial="exact">
      <Real start="6" unit="mag" min="-30" max="30"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="st_misalignment[1]" valueReference="80" description="Star tracker mounting error: rotation vector of the tracker frame relative to its nominal mount (the boresight st_boresight_B when zero)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="st_misalignment[2]" valueReference="81" description="Star tracker mounting error: rotation vector of the tracker frame relative to its nominal mount (the boresight st_boresight_B when zero)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="st_misalignment[3]" valueReference="82" description="Star tracker mounting error: rotation vector of the tracker frame relative to its nominal mount (the boresight st_boresight_B when zero)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="r_N[1]" valueReference="83" description="Position from the plant, inertial (|r_N| above the Earth&apos;s surface, 6378.137 km; unconnected: the default orbit&apos;s initial position)" causality="input" variability="continuous">
      <Real start="6740440" unit="m" displayUnit="km" min="-10000000000" max="10000000000"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="r_N[2]" valueReference="84" description="Position from the plant, inertial (|r_N| above the Earth&apos;s surface, 6378.137 km; unconnected: the default orbit&apos;s initial position)" causality="input" variability="continuous">
      <Real start="0" unit="m" displayUnit="km" min="-10000000000" max="10000000000"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="r_N[3]" valueReference="85" description="Position from the plant, inertial (|r_N| above the Earth&apos;s surface, 6378.137 km; unconnected: the default orbit&apos;s initial position)" causality="input" variability="continuous">
      <Real start="0" unit="m" displayUnit="km" min="-10000000000" max="10000000000"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="v_N[1]" valueReference="86" description="Velocity from the plant, inertial, for the aberration (|v_N| &lt; 1.12e5 m/s; unconnected: the default orbit&apos;s initial velocity)" causality="input" variability="continuous">
      <Real start="0" unit="m/s" min="-112000" max="112000"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="v_N[2]" valueReference="87" description="Velocity from the plant, inertial, for the aberration (|v_N| &lt; 1.12e5 m/s; unconnected: the default orbit&apos;s initial velocity)" causality="input" variability="continuous">
      <Real start="5949.477366838472" unit="m/s" min="-112000" max="112000"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="v_N[3]" valueReference="88" description="Velocity from the plant, inertial, for the aberration (|v_N| &lt; 1.12e5 m/s; unconnected: the default orbit&apos;s initial velocity)" causality="input" variability="continuous">
      <Real start="4992.204264211737" unit="m/s" min="-112000" max="112000"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="omega_BN_B[1]" valueReference="89" description="Body rate relative to N from the plant, body axes, for the rate limit and the smear (unconnected: 0)" causality="input" variability="continuous">
      <Real start="0" unit="rad/s" displayUnit="deg/s" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="omega_BN_B[2]" valueReference="90" description="Body rate relative to N from the plant, body axes, for the rate limit and the smear (unconnected: 0)" causality="input" variability="continuous">
      <Real start="0" unit="rad/s" displayUnit="deg/s" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="omega_BN_B[3]" valueReference="91" description="Body rate relative to N from the plant, body axes, for the rate limit and the smear (unconnected: 0)" causality="input" variability="continuous">
      <Real start="0" unit="rad/s" displayUnit="deg/s" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="sun_N[1]" valueReference="92" description="Unit vector from the spacecraft to the Sun, inertial (|sun_N| = 1 within 1e-6; unconnected: the plant&apos;s at t = 0 of the default mission)" causality="input" variability="continuous">
      <Real start="0.0536591863892843" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="sun_N[2]" valueReference="93" description="Unit vector from the spacecraft to the Sun, inertial (|sun_N| = 1 within 1e-6; unconnected: the plant&apos;s at t = 0 of the default mission)" causality="input" variability="continuous">
      <Real start="-0.9161836205607944" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="sun_N[3]" valueReference="94" description="Unit vector from the spacecraft to the Sun, inertial (|sun_N| = 1 within 1e-6; unconnected: the plant&apos;s at t = 0 of the default mission)" causality="input" variability="continuous">
      <Real start="-0.39715017956958615" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="moon_N[1]" valueReference="95" description="Unit vector from the spacecraft to the Moon, inertial (|moon_N| = 1 within 1e-6; unconnected: the plant&apos;s at t = 0 of the default mission)" causality="input" variability="continuous">
      <Real start="0.8524657409777702" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="moon_N[2]" valueReference="96" description="Unit vector from the spacecraft to the Moon, inertial (|moon_N| = 1 within 1e-6; unconnected: the plant&apos;s at t = 0 of the default mission)" causality="input" variability="continuous">
      <Real start="-0.47197868326981424" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="moon_N[3]" valueReference="97" description="Unit vector from the spacecraft to the Moon, inertial (|moon_N| = 1 within 1e-6; unconnected: the plant&apos;s at t = 0 of the default mission)" causality="input" variability="continuous">
      <Real start="-0.22480721295837805" unit="1" min="-1.1" max="1.1"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="st_status" valueReference="98" description="Star tracker status: 0 tracking, 1 Sun in its exclusion cone, 2 Earth, 3 Moon, 4 rate too high, 5 acquiring, 6 fewer than 2 stars (the first that holds, in this order); st_n = 0 unless 0. st_ideal: 0 with a star, 6 without" causality="output" variability="discrete" initial="calculated">
      <Integer min="0" max="6"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="st_q[1]" valueReference="99" description="Star tracker attitude quaternion, scalar last (q = [e sin(a/2), cos(a/2)], q4 &gt;= 0), A(q) = (q4^2 - |q13|^2) I - 2 q4 [q13 x] + 2 q13 q13^T = A_BN as the tracker measures it (v_B = A(q) v_N; q-method of the stars output, st_s against st_v, equal weights); [0, 0, 0, 1] when st_q_valid is false" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="st_q[2]" valueReference="100" description="Star tracker attitude quaternion, scalar last (q = [e sin(a/2), cos(a/2)], q4 &gt;= 0), A(q) = (q4^2 - |q13|^2) I - 2 q4 [q13 x] + 2 q13 q13^T = A_BN as the tracker measures it (v_B = A(q) v_N; q-method of the stars output, st_s against st_v, equal weights); [0, 0, 0, 1] when st_q_valid is false" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="st_q[3]" valueReference="101" description="Star tracker attitude quaternion, scalar last (q = [e sin(a/2), cos(a/2)], q4 &gt;= 0), A(q) = (q4^2 - |q13|^2) I - 2 q4 [q13 x] + 2 q13 q13^T = A_BN as the tracker measures it (v_B = A(q) v_N; q-method of the stars output, st_s against st_v, equal weights); [0, 0, 0, 1] when st_q_valid is false" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="st_q[4]" valueReference="102" description="Star tracker attitude quaternion, scalar last (q = [e sin(a/2), cos(a/2)], q4 &gt;= 0), A(q) = (q4^2 - |q13|^2) I - 2 q4 [q13 x] + 2 q13 q13^T = A_BN as the tracker measures it (v_B = A(q) v_N; q-method of the stars output, st_s against st_v, equal weights); [0, 0, 0, 1] when st_q_valid is false" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="st_q_valid" valueReference="103" description="st_q holds a solution (at least 2 non-parallel stars output)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="epoch_jd" valueReference="104" description="Julian date (UTC) of t = 0, as the plant&apos;s (1900-01-01 to before 2100-01-01): the Earth&apos;s orbital velocity for the aberration" causality="parameter" variability="fixed" initial="exact">
      <Real start="2461034.5" unit="d" min="2415020.5" max="2488069.5"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="st_ideal" valueReference="105" description="true: the seed&apos;s ideal tracker (no occultation, exclusion, rate limit, smear, acquisition or aberration), bit for bit as before" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="st_boresight_B[1]" valueReference="106" description="Nominal boresight, body axes (a unit vector within 1e-6, normalised); the nominal mount is the smallest rotation taking +Z_B to it" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="1" min="-1.000001" max="1.000001"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="st_boresight_B[2]" valueReference="107" description="Nominal boresight, body axes (a unit vector within 1e-6, normalised); the nominal mount is the smallest rotation taking +Z_B to it" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="1" min="-1.000001" max="1.000001"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="st_boresight_B[3]" valueReference="108" description="Nominal boresight, body axes (a unit vector within 1e-6, normalised); the nominal mount is the smallest rotation taking +Z_B to it" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" unit="1" min="-1.000001" max="1.000001"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="st_sun_exclusion" valueReference="109" description="No output with the Sun (in sight: not behind the Earth) closer than this to the boresight" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.6981317007977318" unit="rad" displayUnit="deg" min="0" max="3.141592653589793"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable name="st_earth_exclusion" valueReference="110" description="No output with the Earth&apos;s limb (with st_earth_atmosphere) closer than this to the boresight, or the boresight on the Earth" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.4363323129985824" unit="rad" displayUnit="deg" min="0" max="3.141592653589793"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable name="st_moon_exclusion" valueReference="111" description="No output with the Moon (in sight) closer than this to the boresight" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.17453292519943295" unit="rad" displayUnit="deg" min="0" max="3.141592653589793"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable name="st_earth_atmosphere" valueReference="112" description="Height above the surface (R = 6378.137 km) that still occults a star and bounds the Earth&apos;s limb" causality="parameter" variability="fixed" initial="exact">
      <Real start="100000" unit="m" displayUnit="km" min="0" max="1000000"/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable name="st_rate_max" valueReference="113" description="No output above this rate across the boresight (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.03490658503988659" unit="rad/s" displayUnit="deg/s" min="0" max="100"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable name="st_exposure" valueReference="114" description="Exposure time: the smear of a star image is |omega x s| times it" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.1" unit="s" min="0" max="10"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable name="st_psf_width" valueReference="115" description="1 sigma width of a star image at rest (&gt; 0): the smear&apos;s scale, sigma_along = st_sigma g^(3/4), sigma_across = st_sigma g^(1/4), g = 1 + L^2/(12 w^2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0002908882086657216" unit="rad" displayUnit="arcsec" min="0" max="0.1"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable name="st_acquisition_time" valueReference="116" description="Good conditions needed before the first output at the start and after any outage (counted in updates: st_acquisition_time / st_period, rounded up)" causality="parameter" variability="fixed" initial="exact">
      <Real start="2" unit="s" min="0" max="1000000"/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable name="st_aberration" valueReference="117" description="st_s carries the stellar aberration of v_N plus the Earth&apos;s orbital velocity (st_v stays the catalogue&apos;s)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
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
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="99" dependencies=""/>
      <Unknown index="100" dependencies=""/>
      <Unknown index="101" dependencies=""/>
      <Unknown index="102" dependencies=""/>
      <Unknown index="103" dependencies=""/>
      <Unknown index="104" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="13" dependencies="10 11 12 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="14" dependencies="10 11 12 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="15" dependencies="10 11 12 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="16" dependencies="52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="17" dependencies="52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="19" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="20" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="21" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="22" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="25" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="26" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="28" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="29" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="30" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="31" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="32" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="33" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="34" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="35" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="39" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="40" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="41" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="42" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="43" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="44" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="45" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="46" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="47" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="48" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="49" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="50" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="51" dependencies="52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="99" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="100" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="101" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="102" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="103" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
      <Unknown index="104" dependencies="1 2 3 4 5 6 7 8 9 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 90 91 92 93 94 95 96 97 98 105 106 107 108 109 110 111 112 113 114 115 116 117 118"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
