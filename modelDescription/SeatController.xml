<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="SeatController" guid="{e8cc6213-d859-26b4-4149-3ceef1c238a7}" description="Semi-active MR seat controller: ADRC (Kalman-filtered LESO + PD) with a saturation-aware limiter and ANFIS or exact inverse, the semi-active anchor laws (skyhook, ADD, mixed skyhook-ADD, clipped-optimal LQR), ideal or realistic sensors, paper and tuned presets; every comparison strategy in one FMU" author="mr-seat-fmu developers" version="1.1.0" generationTool="mr-seat-fmu export 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="SeatController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="A"><BaseUnit A="1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
    <Unit name="1/kg"><BaseUnit kg="-1"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="m2"><BaseUnit m="2"/></Unit>
    <Unit name="m2/s2"><BaseUnit m="2" s="-2"/></Unit>
    <Unit name="m2/s4"><BaseUnit m="2" s="-4"/></Unit>
    <Unit name="m2/s5"><BaseUnit m="2" s="-5"/></Unit>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
    <Unit name="1/s2"><BaseUnit s="-2"/></Unit>
    <Unit name="1/s4"><BaseUnit s="-4"/></Unit>
    <Unit name="1/kg2"><BaseUnit kg="-2"/></Unit>
    <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
    <Unit name="N.s/m"><BaseUnit kg="1" s="-1"/></Unit>
    <Unit name="1"><BaseUnit/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Strategy" description="How the controller turns its estimates into a current">
      <Enumeration>
        <Item name="passive_soft" value="0" description="Passive soft: 0 A"/>
        <Item name="passive_constant" value="1" description="Passive: the constant current i_passive"/>
        <Item name="skyhook" value="2" description="Skyhook on-off: I_max when dz_s/dt * dx/dt &gt; 0, else 0 A"/>
        <Item name="adrc_anfis" value="3" description="ADRC + ANFIS inverse (hybrid-trained)"/>
        <Item name="adrc_csa_anfis" value="4" description="ADRC + CSA-ANFIS inverse"/>
        <Item name="adrc_icsa_anfis" value="5" description="ADRC + ICSA-ANFIS inverse (the paper's controller)"/>
        <Item name="adrc_exact" value="6" description="ADRC + exact numerical inverse of the damper model"/>
        <Item name="add" value="7" description="Acceleration-driven damper (ADD; Savaresi et al. 2005): I_max when d2z_s/dt2 * dx/dt &gt; 0"/>
        <Item name="sh_add" value="8" description="Mixed skyhook-ADD (Savaresi &amp; Spelta 2007): skyhook below, ADD above the crossover sh_add_crossover"/>
        <Item name="lqr_clipped" value="9" description="Clipped-optimal LQR (Dyke et al. 1996) on the estimated seat-driver state"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Preset" description="Where the parameters that are not set come from">
      <Enumeration>
        <Item name="paper" value="0" description="The paper's reading: r = 0, k_p = omega_c^2, k_d = 2 xi omega_c, the inverse asked for every demand"/>
        <Item name="tuned" value="1" description="Tuned by measurement on the reference plant (the default)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Sensors" description="Which measurements the observation layer uses">
      <Enumeration>
        <Item name="ideal" value="0" description="All five measurements used as given"/>
        <Item name="realistic" value="1" description="Only seat_acceleration and stroke (and cab_acceleration with cab_accelerometer): the Kalman filters estimate velocities and position"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Reference" description="The reference r of the PD law (Eq. 22)">
      <Enumeration>
        <Item name="zero" value="0" description="r = 0: hold the absolute seat position (the paper)"/>
        <Item name="washout" value="1" description="r = first-order low-pass of the seat displacement at washout_cutoff: regulate its fast part only"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Informational messages: initialisation, parameter changes, clamped inputs."/>
    <Category name="logCalls" description="A trace of every FMI function call with its arguments."/>
    <Category name="logStatusWarning" description="Messages that come with status fmi2Warning."/>
    <Category name="logStatusDiscard" description="Messages that come with status fmi2Discard."/>
    <Category name="logStatusError" description="Messages that come with status fmi2Error."/>
    <Category name="logStatusFatal" description="Messages that come with status fmi2Fatal."/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="seat_displacement" valueReference="0" description="Measured seat displacement z_s about static equilibrium (NaN/Inf: a failed sample, the estimates are held); not read with sensors = realistic" causality="input" variability="continuous">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="seat_velocity" valueReference="1" description="Measured seat velocity dz_s/dt; not read with sensors = realistic" causality="input" variability="continuous">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="seat_acceleration" valueReference="2" description="Measured seat acceleration d2z_s/dt2 (the seat accelerometer)" causality="input" variability="continuous">
      <Real start="0" unit="m/s2"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="stroke" valueReference="3" description="Measured damper stroke x = z_s - z_c (the stroke sensor)" causality="input" variability="continuous">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="stroke_velocity" valueReference="4" description="Measured stroke velocity dx/dt; not read with sensors = realistic" causality="input" variability="continuous">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="cab_acceleration" valueReference="5" description="Measured cab floor acceleration d2z_c/dt2; read only with sensors = realistic and cab_accelerometer" causality="input" variability="continuous">
      <Real start="0" unit="m/s2"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="current" valueReference="6" description="Commanded damper coil current for the coming step, in [0, I_max]" causality="output" variability="continuous" initial="calculated">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="force_demand" valueReference="7" description="Damper force asked for after the limiter and the semi-active constraint (strategies other than ADRC: the quasi-static force of their current)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="disturbance_estimate" valueReference="8" description="Total disturbance z_3 estimated by the extended state observer (Eq. 20)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="force_command" valueReference="9" description="ADRC force command u = (u_0 - g z_3)/b_0 before the limiter (Eqs. 21-22, 26); it differs from force_demand exactly when the limiter clips" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="strategy" valueReference="0" description="Control strategy; every row of the comparison in one FMU. Follows the preset unless set: paper = adrc_icsa_anfis (the paper's controller), tuned = the best measured (the start value)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Strategy" start="8"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="preset" valueReference="1" description="Values of every parameter not set explicitly: tuned (the default; the start values shown) or paper (the paper's reading, Table 4 reproducible)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Preset" start="1"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="sensors" valueReference="2" description="Sensor configuration: ideal (all measurements used) or realistic (seat accelerometer and stroke sensor, optionally a cab accelerometer; every strategy uses the same estimates)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Sensors" start="0"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="reference" valueReference="3" description="Reference of the PD law: zero (the paper) or washout (low-pass of the seat displacement at washout_cutoff)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Reference" start="1"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="omega_c" valueReference="10" description="Controller bandwidth; k_p = omega_c^2, k_d = 2 xi omega_c (Eq. 22) unless k_p, k_d are set" causality="parameter" variability="fixed" initial="exact">
      <Real start="50" unit="rad/s" min="1e-9"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="omega_o" valueReference="11" description="Observer bandwidth; beta = (3 omega_o, 3 omega_o^2, omega_o^3) (Eq. 25)" causality="parameter" variability="fixed" initial="exact">
      <Real start="849.92869" unit="rad/s" min="1e-9"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="xi" valueReference="12" description="Damping ratio of the PD law; k_d = 2 xi omega_c unless k_d is set" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" min="1e-9"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="k_p" valueReference="13" description="PD gain on the seat displacement about the reference (Eq. 22); follows omega_c^2 when omega_c or xi is set and k_p is not" causality="parameter" variability="fixed" initial="exact">
      <Real start="11917.812893" unit="1/s2" min="0"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="k_d" valueReference="14" description="PD gain on the seat velocity (Eq. 22); k_d/|b0| is the sky-damping in N.s/m; follows 2 xi omega_c when omega_c or xi is set and k_d is not" causality="parameter" variability="fixed" initial="exact">
      <Real start="1001.736047" unit="1/s" min="0"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="disturbance_gain" valueReference="15" description="Share g of the estimated disturbance z_3 cancelled: u = (u_0 - g z_3)/b_0 (the paper: 1)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.409727" unit="1" min="0"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="washout_cutoff" valueReference="16" description="Cut-off of the washout reference (reference = washout)" causality="parameter" variability="fixed" initial="exact">
      <Real start="18.65352" unit="rad/s" min="1e-9"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="b0" valueReference="17" description="Nominal input gain; follows -1/m_s unless set (Eqs. 17-18; negative: the force acts -F on the seat)" causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.1" unit="1/kg"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="I_max" valueReference="18" description="Largest current the controller commands (the on current of the on-off laws)" causality="parameter" variability="fixed" initial="exact">
      <Real start="2.899658" unit="A" min="1e-6"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="m_s" valueReference="19" description="Seat mass used by the controller (b0 = -1/m_s unless b0 is set; the LQR plant)" causality="parameter" variability="fixed" initial="exact">
      <Real start="10" unit="kg" min="1e-9"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="i_passive" valueReference="20" description="Current of strategy passive_constant" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" unit="A" min="0"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="sh_add_crossover" valueReference="21" description="Crossover alpha of the mixed skyhook-ADD law: skyhook where |d2z_s/dt2| &lt;= alpha |dz_s/dt|, ADD elsewhere" causality="parameter" variability="fixed" initial="exact">
      <Real start="58.876025" unit="rad/s" min="1e-9"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="lqr_m_b" valueReference="22" description="Clipped-optimal LQR plant: driver mass (Table 3)" causality="parameter" variability="fixed" initial="exact">
      <Real start="80" unit="kg" min="1e-9"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="lqr_k_b" valueReference="23" description="Clipped-optimal LQR plant: driver stiffness" causality="parameter" variability="fixed" initial="exact">
      <Real start="102000" unit="N/m" min="1e-9"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="lqr_c_b" valueReference="24" description="Clipped-optimal LQR plant: driver damping" causality="parameter" variability="fixed" initial="exact">
      <Real start="560" unit="N.s/m" min="0"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="lqr_k_s" valueReference="25" description="Clipped-optimal LQR plant: seat suspension stiffness" causality="parameter" variability="fixed" initial="exact">
      <Real start="13160" unit="N/m" min="0"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="lqr_q_stroke" valueReference="26" description="Clipped-optimal LQR: weight of the stroke x^2 against the driver acceleration^2" causality="parameter" variability="fixed" initial="exact">
      <Real start="10000" unit="1/s4" min="1e-12"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="lqr_r_force" valueReference="27" description="Clipped-optimal LQR: weight of the force F^2 against the driver acceleration^2" causality="parameter" variability="fixed" initial="exact">
      <Real start="1e-6" unit="1/kg2" min="1e-18"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="r_x" valueReference="28" description="Kalman filter: variance of the seat displacement noise (0 = exact measurement)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m2" min="0"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="r_v" valueReference="29" description="Kalman filter: variance of the seat velocity noise" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m2/s2" min="0"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="r_a" valueReference="30" description="Kalman filter: variance of the seat (and cab) acceleration noise" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m2/s4" min="0"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="q" valueReference="31" description="Kalman filter: intensity of the white-jerk process noise of the seat" causality="parameter" variability="fixed" initial="exact">
      <Real start="100" unit="m2/s5" min="1e-12"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="accel_highpass" valueReference="32" description="Realistic sensors: cut-off of the high-pass that removes the accelerometers' bias" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.3" unit="rad/s" min="1e-9"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="r_stroke" valueReference="33" description="Realistic sensors: variance of the stroke-sensor noise (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real start="4e-10" unit="m2" min="0"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="q_stroke" valueReference="34" description="Realistic sensors: white-jerk intensity of the stroke's kinematic model" causality="parameter" variability="fixed" initial="exact">
      <Real start="100" unit="m2/s5" min="1e-12"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="pseudo_r_x" valueReference="35" description="Realistic sensors: variance of the zero pseudo-measurement that bounds the integrated seat displacement" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0009" unit="m2" min="1e-18"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="pseudo_r_v" valueReference="36" description="Realistic sensors: variance of the zero pseudo-measurement that bounds the integrated seat velocity" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.04" unit="m2/s2" min="1e-18"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="saturation_aware" valueReference="0" description="A demand clipped at a bound commands that bound's current (I_max or 0 A); the inverse is asked only strictly inside the feasible band, an ANFIS model only inside its training ranges (the paper: false)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="cab_accelerometer" valueReference="1" description="Realistic sensors: a cab floor accelerometer is connected to cab_acceleration" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="inverse_model" valueReference="0" description="Inverse model of the ADRC + ANFIS strategies: empty = the strategy's own (anfis.json, csa_anfis.json, icsa_anfis.json in resources/); else a file name in resources/ or an absolute path" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies="1 2 3 4 5 6"/>
      <Unknown index="8" dependencies="1 2 3 4 5 6"/>
      <Unknown index="9" dependencies="1 2 3 4 6"/>
      <Unknown index="10" dependencies="1 2 3 4 6"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
