<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="SeatController" guid="{215b0fb9-1981-c9a9-7e67-f0cfef52185a}" description="Semi-active MR seat controller: ADRC (Kalman-filtered LESO + PD) with a saturation-aware limiter and ANFIS or exact inverse, the semi-active anchor laws (skyhook, ADD, mixed skyhook-ADD, clipped-optimal LQR), ideal or realistic sensors, paper and tuned presets; every comparison strategy in one FMU" author="mr-seat-fmu developers" version="1.3.0" generationTool="mr-seat-fmu export 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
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
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="m2/s"><BaseUnit m="2" s="-1"/></Unit>
    <Unit name="N2.s"><BaseUnit kg="2" m="2" s="-3"/></Unit>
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
        <Item name="mpc" value="10" description="Model predictive control of the damper force on the 3-DOF plant (Kalman-estimated state, road velocity predicted zero, the damper's force band as constraint), through the inverse of mpc_inverse"/>
        <Item name="mpc_anfis" value="11" description="Explicit MPC: an ANFIS policy (mpc_anfis_&lt;sensors&gt;.json, one per sensor configuration) of the Kalman-estimated plant state, trained on the MPC's decisions at the states it visits (DAgger), giving the force's place in the damper's band, through the exact inverse"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Preset" description="Which parameters a preset overrides, and with what">
      <Enumeration>
        <Item name="paper" value="0" description="The paper's reading overrides the parameters that say so: r = 0, k_p = omega_c^2, k_d = 2 xi omega_c, omega_o = 4 omega_c, b0 = -1/m_s, the inverse asked for every demand"/>
        <Item name="tuned" value="1" description="The values tuned for the sensor configuration (presets/tuned.json) override the parameters that say so (the default)"/>
        <Item name="none" value="2" description="Every parameter as written (their start values are the tuned values for ideal sensors)"/>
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
    <SimpleType name="MpcInverse" description="How the MPC's force becomes a current">
      <Enumeration>
        <Item name="exact" value="0" description="The exact numerical inverse of the damper model"/>
        <Item name="anfis" value="1" description="The ANFIS inverse (hybrid-trained, anfis.json)"/>
        <Item name="csa_anfis" value="2" description="The CSA-ANFIS inverse (csa_anfis.json)"/>
        <Item name="icsa_anfis" value="3" description="The ICSA-ANFIS inverse (icsa_anfis.json)"/>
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
    <ScalarVariable name="force_demand" valueReference="7" description="Damper force asked for after the limiter and the semi-active constraint (on-off and passive strategies: the quasi-static force of their current)" causality="output" variability="continuous" initial="calculated">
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
    <ScalarVariable name="fallback_count" valueReference="0" description="Samples since the start at which the strategy could not decide as designed and used its fallback (the model-based laws: sh_add on the same estimates)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="warning_count" valueReference="1" description="Samples since the start that were held with a warning (a non-finite measurement or result); each run of them is logged once" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="strategy" valueReference="2" description="Control strategy; every row of the comparison in one FMU. The paper's controller is adrc_icsa_anfis with preset = paper. Never overridden by a preset" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Strategy" start="10"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="preset" valueReference="3" description="Preset: tuned (the default) overrides the tuned parameters with the values tuned for the sensor configuration; paper overrides the parameters of the paper's reading (Table 4 reproducible); none uses every parameter as written. Each parameter's description says what a preset does to it" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Preset" start="1"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="sensors" valueReference="4" description="Sensor configuration: ideal (all measurements used) or realistic (seat accelerometer and stroke sensor, optionally a cab accelerometer; every strategy uses the same estimates)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Sensors" start="0"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="cab_accelerometer" valueReference="0" description="Realistic sensors: a cab floor accelerometer is connected to cab_acceleration" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="I_max" valueReference="10" description="Largest current the controller commands (the on current of the on-off laws). Overridden: preset = paper sets I_max = 3; preset = tuned sets the tuned value (ideal I_max = 2.909691451322992, realistic I_max = 2.91843114836753, realistic_cab_accelerometer I_max = 2.9113138125518914); preset = none uses the value written." causality="parameter" variability="fixed" initial="exact">
      <Real start="2.909691451322992" unit="A" min="1e-6"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="i_passive" valueReference="11" description="Current of strategy passive_constant" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" unit="A" min="0"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="reference" valueReference="5" description="Reference of the PD law: zero (the paper) or washout (low-pass of the seat displacement at washout_cutoff). Overridden: preset = paper sets zero; preset = tuned sets the tuned value (ideal washout, realistic washout, realistic_cab_accelerometer washout); preset = none uses the value written." causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Reference" start="1"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="omega_c" valueReference="12" description="Controller bandwidth of the paper's parametrisation (Sect. 4.1): with preset = paper, k_p = omega_c^2, k_d = 2 xi omega_c and omega_o = 4 omega_c; unused otherwise" causality="parameter" variability="fixed" initial="exact">
      <Real start="50" unit="rad/s" min="1e-9"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="xi" valueReference="13" description="Damping ratio of the paper's parametrisation: with preset = paper, k_d = 2 xi omega_c; unused otherwise" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" unit="1" min="1e-9"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="omega_o" valueReference="14" description="Observer bandwidth; beta = (3 omega_o, 3 omega_o^2, omega_o^3) (Eq. 25). Overridden: preset = paper sets omega_o = 4 omega_c; preset = tuned sets the tuned value (ideal omega_o = 825.8927982495601, realistic omega_o = 1138.5802826126815, realistic_cab_accelerometer omega_o = 1484.2600130676838); preset = none uses the value written." causality="parameter" variability="fixed" initial="exact">
      <Real start="825.8927982495601" unit="rad/s" min="1e-9"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="k_p" valueReference="15" description="PD gain on the seat displacement about the reference (Eq. 22). Overridden: preset = paper sets k_p = omega_c^2; preset = tuned sets the tuned value (ideal k_p = 11141.057983151872, realistic k_p = 2540.955074455823, realistic_cab_accelerometer k_p = 4404.997714110847); preset = none uses the value written." causality="parameter" variability="fixed" initial="exact">
      <Real start="11141.057983151872" unit="1/s2" min="0"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="k_d" valueReference="16" description="PD gain on the seat velocity (Eq. 22); k_d/|b0| is the sky-damping in N.s/m. Overridden: preset = paper sets k_d = 2 xi omega_c; preset = tuned sets the tuned value (ideal k_d = 954.6699602384164, realistic k_d = 1283.2040541814313, realistic_cab_accelerometer k_d = 2902.8955886578788); preset = none uses the value written." causality="parameter" variability="fixed" initial="exact">
      <Real start="954.6699602384164" unit="1/s" min="0"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="disturbance_gain" valueReference="17" description="Share g of the estimated disturbance z_3 cancelled: u = (u_0 - g z_3)/b0 (the paper: 1). Overridden: preset = paper sets disturbance_gain = 1; preset = tuned sets the tuned value (ideal disturbance_gain = 0.9779847051577923, realistic disturbance_gain = 0.7041683449174019, realistic_cab_accelerometer disturbance_gain = 0.7232351790679141); preset = none uses the value written." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.9779847051577923" unit="1" min="0"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="washout_cutoff" valueReference="18" description="Cut-off of the washout reference (reference = washout). Overridden: preset = paper sets washout_cutoff = 1; preset = tuned sets the tuned value (ideal washout_cutoff = 18.740040990875137, realistic washout_cutoff = 0.10202298800567378, realistic_cab_accelerometer washout_cutoff = 0.12340566215120305); preset = none uses the value written." causality="parameter" variability="fixed" initial="exact">
      <Real start="18.740040990875137" unit="rad/s" min="1e-9"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="saturation_aware" valueReference="1" description="A demand clipped at a bound commands that bound's current (I_max or 0 A); the inverse is asked only strictly inside the feasible band, an ANFIS model only inside its training ranges (the paper: false). Overridden: preset = paper sets false; preset = tuned sets the tuned value (ideal true, realistic true, realistic_cab_accelerometer true); preset = none uses the value written." causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="b0" valueReference="19" description="Nominal input gain of the ADRC (Eqs. 17-18; negative: the force acts -F on the seat); nonzero. Overridden: preset = paper sets b0 = -1/m_s; preset = none uses the value written." causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.1" unit="1/kg"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="sh_add_crossover" valueReference="20" description="Crossover alpha of the mixed skyhook-ADD law: skyhook where |d2z_s/dt2| &lt;= alpha |dz_s/dt|, ADD elsewhere. Overridden: preset = paper sets sh_add_crossover = 20; preset = tuned sets the tuned value (ideal sh_add_crossover = 59.01899026977601, realistic sh_add_crossover = 83.8537134773866, realistic_cab_accelerometer sh_add_crossover = 84.26694615841961); preset = none uses the value written." causality="parameter" variability="fixed" initial="exact">
      <Real start="59.01899026977601" unit="rad/s" min="1e-9"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="m_b" valueReference="21" description="Plant model of the model-based laws and b0 (Eq. 1, Table 3): driver mass" causality="parameter" variability="fixed" initial="exact">
      <Real start="80" unit="kg" min="1e-9"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="k_b" valueReference="22" description="Plant model: driver (cushion) stiffness" causality="parameter" variability="fixed" initial="exact">
      <Real start="102000" unit="N/m" min="1e-9"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="c_b" valueReference="23" description="Plant model: driver (cushion) damping" causality="parameter" variability="fixed" initial="exact">
      <Real start="560" unit="N.s/m" min="0"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="m_s" valueReference="24" description="Plant model: seat mass (with preset = paper also b0 = -1/m_s)" causality="parameter" variability="fixed" initial="exact">
      <Real start="10" unit="kg" min="1e-9"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="k_s" valueReference="25" description="Plant model: seat suspension stiffness between seat and cab" causality="parameter" variability="fixed" initial="exact">
      <Real start="13160" unit="N/m" min="0"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="m_c" valueReference="26" description="Plant model: cab mass" causality="parameter" variability="fixed" initial="exact">
      <Real start="205" unit="kg" min="1e-9"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="k_c" valueReference="27" description="Plant model: cab mount stiffness on the road" causality="parameter" variability="fixed" initial="exact">
      <Real start="20135" unit="N/m" min="1e-9"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="c_c" valueReference="28" description="Plant model: cab mount damping on the road" causality="parameter" variability="fixed" initial="exact">
      <Real start="1750" unit="N.s/m" min="0"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="lqr_q_stroke" valueReference="29" description="Clipped-optimal LQR: weight of the stroke x^2 against the driver acceleration^2. Overridden: preset = paper sets lqr_q_stroke = 10000; preset = tuned sets the tuned value (ideal lqr_q_stroke = 1068552.753228476, realistic lqr_q_stroke = 1138199.1144716355, realistic_cab_accelerometer lqr_q_stroke = 787969.1499285207); preset = none uses the value written." causality="parameter" variability="fixed" initial="exact">
      <Real start="1068552.753228476" unit="1/s4" min="1e-12"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="lqr_r_force" valueReference="30" description="Clipped-optimal LQR: weight of the force F^2 against the driver acceleration^2. Overridden: preset = paper sets lqr_r_force = 0.000001; preset = tuned sets the tuned value (ideal lqr_r_force = 0.00000000003447909674224297, realistic lqr_r_force = 0.0000000000017154976375049067, realistic_cab_accelerometer lqr_r_force = 0.000000000001231882988500377); preset = none uses the value written." causality="parameter" variability="fixed" initial="exact">
      <Real start="3.447909674224297e-11" unit="1/kg2" min="1e-18"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="r_x" valueReference="31" description="Kalman filter: variance of the seat displacement noise (0 = exact measurement)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m2" min="0"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="r_v" valueReference="32" description="Kalman filter: variance of the seat velocity noise" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m2/s2" min="0"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="r_a" valueReference="33" description="Kalman filter: variance of the seat (and cab) acceleration noise" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m2/s4" min="0"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="q" valueReference="34" description="Kalman filter: intensity of the white-jerk process noise of the seat" causality="parameter" variability="fixed" initial="exact">
      <Real start="100" unit="m2/s5" min="1e-12"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="accel_highpass" valueReference="35" description="Realistic sensors: cut-off of the high-pass that removes the accelerometers' bias" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.3" unit="rad/s" min="1e-9"/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="r_stroke" valueReference="36" description="Realistic sensors: variance of the stroke-sensor noise (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real start="4e-10" unit="m2" min="0"/>
    </ScalarVariable>
    <!-- 46 -->
    <ScalarVariable name="q_stroke" valueReference="37" description="Realistic sensors: white-jerk intensity of the stroke's kinematic model" causality="parameter" variability="fixed" initial="exact">
      <Real start="100" unit="m2/s5" min="1e-12"/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="pseudo_r_x" valueReference="38" description="Realistic sensors: variance of the zero pseudo-measurement that bounds the integrated seat displacement" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0009" unit="m2" min="1e-18"/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="pseudo_r_v" valueReference="39" description="Realistic sensors: variance of the zero pseudo-measurement that bounds the integrated seat velocity" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.04" unit="m2/s2" min="1e-18"/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="mpc_horizon" valueReference="40" description="MPC: prediction horizon (at most 100 intervals)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.3" unit="s" min="0.001"/>
    </ScalarVariable>
    <!-- 50 -->
    <ScalarVariable name="mpc_interval" valueReference="41" description="MPC: interval over which each predicted force is held" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.01" unit="s" min="0.0001"/>
    </ScalarVariable>
    <!-- 51 -->
    <ScalarVariable name="mpc_q_stroke" valueReference="42" description="MPC: weight of the stroke x^2 against the driver acceleration^2. Overridden: preset = tuned sets the tuned value (ideal mpc_q_stroke = 2590.6823152844327, realistic mpc_q_stroke = 2775.4058301882046, realistic_cab_accelerometer mpc_q_stroke = 1297.4791062205647); preset = none uses the value written." causality="parameter" variability="fixed" initial="exact">
      <Real start="2590.6823152844327" unit="1/s4" min="0"/>
    </ScalarVariable>
    <!-- 52 -->
    <ScalarVariable name="mpc_r_force" valueReference="43" description="MPC: weight of the force F^2 against the driver acceleration^2. Overridden: preset = tuned sets the tuned value (ideal mpc_r_force = 0.00001693987601291434, realistic mpc_r_force = 0.0000008256071204431129, realistic_cab_accelerometer mpc_r_force = 0.0000034328027691598103); preset = none uses the value written." causality="parameter" variability="fixed" initial="exact">
      <Real start="1.693987601291434e-5" unit="1/kg2" min="1e-15"/>
    </ScalarVariable>
    <!-- 53 -->
    <ScalarVariable name="mpc_r_rate" valueReference="44" description="MPC: weight of the change of force between intervals (dF)^2 against the driver acceleration^2. Overridden: preset = tuned sets the tuned value (ideal mpc_r_rate = 0.0000004969589515717531, realistic mpc_r_rate = 0.0000027974966039964648, realistic_cab_accelerometer mpc_r_rate = 0.00000716599907122108); preset = none uses the value written." causality="parameter" variability="fixed" initial="exact">
      <Real start="4.969589515717531e-7" unit="1/kg2" min="0"/>
    </ScalarVariable>
    <!-- 54 -->
    <ScalarVariable name="mpc_road_intensity" valueReference="45" description="MPC's Kalman filter: intensity of the white road velocity (ISO 8608 class D at 1 m/s: about 2e-4). Overridden: preset = tuned sets the tuned value (ideal mpc_road_intensity = 0.005571640794877996, realistic mpc_road_intensity = 0.002855840184697704, realistic_cab_accelerometer mpc_road_intensity = 0.009340544985451537); preset = none uses the value written." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.005571640794877996" unit="m2/s" min="1e-12"/>
    </ScalarVariable>
    <!-- 55 -->
    <ScalarVariable name="mpc_force_intensity" valueReference="46" description="MPC's Kalman filter: intensity of the white error of the damper force it assumes. Overridden: preset = tuned sets the tuned value (ideal mpc_force_intensity = 3.4097829047554598, realistic mpc_force_intensity = 32.50367842830066, realistic_cab_accelerometer mpc_force_intensity = 50.15064871528879); preset = none uses the value written." causality="parameter" variability="fixed" initial="exact">
      <Real start="3.4097829047554598" unit="N2.s" min="0"/>
    </ScalarVariable>
    <!-- 56 -->
    <ScalarVariable name="mpc_road_velocity_variance" valueReference="47" description="MPC's Kalman filter: variance of the road velocity, whose share of the cab acceleration (c_c/m_c times it) the model leaves out, used with the cab accelerometer (the road velocity of ISO 8608 class D has about 4e-3 at 1 m/s, 1.6e-2 at 2 m/s; 1e-3 did best on both, being correlated in time)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.001" unit="m2/s2" min="0"/>
    </ScalarVariable>
    <!-- 57 -->
    <ScalarVariable name="mpc_r_acceleration" valueReference="48" description="MPC's Kalman filter: least variance of a measured acceleration (r_a is added)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0001" unit="m2/s4" min="1e-12"/>
    </ScalarVariable>
    <!-- 58 -->
    <ScalarVariable name="mpc_r_velocity" valueReference="49" description="MPC's Kalman filter: least variance of a measured velocity (r_v is added)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1e-8" unit="m2/s2" min="1e-16"/>
    </ScalarVariable>
    <!-- 59 -->
    <ScalarVariable name="mpc_r_stroke" valueReference="50" description="MPC's Kalman filter: least variance of the measured stroke (r_stroke is added with realistic sensors)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1e-10" unit="m2" min="1e-16"/>
    </ScalarVariable>
    <!-- 60 -->
    <ScalarVariable name="mpc_max_iterations" valueReference="6" description="MPC: iteration cap of each QP solve; a solve that reaches it uses sh_add for that sample (counted in fallback_count)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="30" min="1" max="1000"/>
    </ScalarVariable>
    <!-- 61 -->
    <ScalarVariable name="mpc_inverse" valueReference="7" description="MPC: the inverse that turns its force into a current (exact, or an ANFIS model of resources/)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="MpcInverse" start="0"/>
    </ScalarVariable>
    <!-- 62 -->
    <ScalarVariable name="inverse_model" valueReference="0" description="ANFIS model of a strategy that reads one (an inverse; for mpc_anfis its policy): empty = the strategy's own (anfis.json, csa_anfis.json, icsa_anfis.json; mpc_anfis_ideal.json, mpc_anfis_realistic.json or mpc_anfis_realistic_cab_accelerometer.json by the sensors, in resources/); else a file name in resources/ or an absolute path" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
    <!-- 63 -->
    <ScalarVariable name="I_max_in_use" valueReference="51" description="The value of I_max in use: as written, or as the preset overrides it" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="A" min="1e-6"/>
    </ScalarVariable>
    <!-- 64 -->
    <ScalarVariable name="reference_in_use" valueReference="8" description="The value of reference in use: as written, or as the preset overrides it" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Enumeration declaredType="Reference"/>
    </ScalarVariable>
    <!-- 65 -->
    <ScalarVariable name="omega_o_in_use" valueReference="52" description="The value of omega_o in use: as written, or as the preset overrides it" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="rad/s" min="1e-9"/>
    </ScalarVariable>
    <!-- 66 -->
    <ScalarVariable name="k_p_in_use" valueReference="53" description="The value of k_p in use: as written, or as the preset overrides it" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/s2" min="0"/>
    </ScalarVariable>
    <!-- 67 -->
    <ScalarVariable name="k_d_in_use" valueReference="54" description="The value of k_d in use: as written, or as the preset overrides it" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/s" min="0"/>
    </ScalarVariable>
    <!-- 68 -->
    <ScalarVariable name="disturbance_gain_in_use" valueReference="55" description="The value of disturbance_gain in use: as written, or as the preset overrides it" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1" min="0"/>
    </ScalarVariable>
    <!-- 69 -->
    <ScalarVariable name="washout_cutoff_in_use" valueReference="56" description="The value of washout_cutoff in use: as written, or as the preset overrides it" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="rad/s" min="1e-9"/>
    </ScalarVariable>
    <!-- 70 -->
    <ScalarVariable name="saturation_aware_in_use" valueReference="2" description="The value of saturation_aware in use: as written, or as the preset overrides it" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 71 -->
    <ScalarVariable name="b0_in_use" valueReference="57" description="The value of b0 in use: as written, or as the preset overrides it" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/kg"/>
    </ScalarVariable>
    <!-- 72 -->
    <ScalarVariable name="sh_add_crossover_in_use" valueReference="58" description="The value of sh_add_crossover in use: as written, or as the preset overrides it" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="rad/s" min="1e-9"/>
    </ScalarVariable>
    <!-- 73 -->
    <ScalarVariable name="lqr_q_stroke_in_use" valueReference="59" description="The value of lqr_q_stroke in use: as written, or as the preset overrides it" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/s4" min="1e-12"/>
    </ScalarVariable>
    <!-- 74 -->
    <ScalarVariable name="lqr_r_force_in_use" valueReference="60" description="The value of lqr_r_force in use: as written, or as the preset overrides it" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/kg2" min="1e-18"/>
    </ScalarVariable>
    <!-- 75 -->
    <ScalarVariable name="mpc_q_stroke_in_use" valueReference="61" description="The value of mpc_q_stroke in use: as written, or as the preset overrides it" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/s4" min="0"/>
    </ScalarVariable>
    <!-- 76 -->
    <ScalarVariable name="mpc_r_force_in_use" valueReference="62" description="The value of mpc_r_force in use: as written, or as the preset overrides it" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/kg2" min="1e-15"/>
    </ScalarVariable>
    <!-- 77 -->
    <ScalarVariable name="mpc_r_rate_in_use" valueReference="63" description="The value of mpc_r_rate in use: as written, or as the preset overrides it" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/kg2" min="0"/>
    </ScalarVariable>
    <!-- 78 -->
    <ScalarVariable name="mpc_road_intensity_in_use" valueReference="64" description="The value of mpc_road_intensity in use: as written, or as the preset overrides it" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m2/s" min="1e-12"/>
    </ScalarVariable>
    <!-- 79 -->
    <ScalarVariable name="mpc_force_intensity_in_use" valueReference="65" description="The value of mpc_force_intensity in use: as written, or as the preset overrides it" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="N2.s" min="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies="1 2 3 4 5 6"/>
      <Unknown index="8" dependencies="1 2 3 4 5 6"/>
      <Unknown index="9" dependencies="1 2 3 4 6"/>
      <Unknown index="10" dependencies="1 2 3 4 6"/>
      <Unknown index="11" dependencies="1 2 3 4 5 6"/>
      <Unknown index="12" dependencies="1 2 3 4 5 6"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
