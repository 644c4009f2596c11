<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="SeatCab" guid="{9986be96-a85c-e1fb-1235-4cde9b6925dc}" description="3-DOF driver-seat-cab plant of Eq. 1 / Table 3 of Yang et al., exact over each step, road as input or from a seeded ISO 8608 generator" author="mr-seat-fmu developers" version="1.0.0" generationTool="mr-seat-fmu export 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="SeatCab" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
    <Unit name="N.s/m"><BaseUnit kg="1" s="-1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="Hz"><BaseUnit s="-1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="RoadClass" description="ISO 8608 road class, by the level G_d(n_0) of the displacement PSD at n_0 = 0.1 cycles/m">
      <Enumeration>
        <Item name="A" value="1" description="G_d(n_0) = 16e-6 m3"/>
        <Item name="B" value="2" description="G_d(n_0) = 64e-6 m3"/>
        <Item name="C" value="3" description="G_d(n_0) = 256e-6 m3"/>
        <Item name="D" value="4" description="G_d(n_0) = 1024e-6 m3"/>
        <Item name="E" value="5" description="G_d(n_0) = 4096e-6 m3"/>
        <Item name="F" value="6" description="G_d(n_0) = 16384e-6 m3"/>
        <Item name="G" value="7" description="G_d(n_0) = 65536e-6 m3"/>
        <Item name="H" value="8" description="G_d(n_0) = 262144e-6 m3"/>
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
    <ScalarVariable name="damper_force" valueReference="0" description="MR damper force F, held over the step; acts -F on the seat and +F on the cab (Eq. 1)" causality="input" variability="continuous">
      <Real start="0" unit="N" nominal="100"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="road_displacement" valueReference="1" description="Road (base) displacement z_0 at the communication point (ignored when road_generator is true)" causality="input" variability="continuous">
      <Real start="0" unit="m" nominal="0.03"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="road_velocity" valueReference="2" description="Road slope over the coming step: z_0 goes linearly to road_displacement + h road_velocity (ignored when road_generator is true)" causality="input" variability="continuous">
      <Real start="0" unit="m/s" nominal="0.1"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="seat_displacement" valueReference="3" description="Seat displacement z_s about static equilibrium" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="seat_velocity" valueReference="4" description="Seat velocity dz_s/dt" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="seat_acceleration" valueReference="5" description="Seat acceleration d2z_s/dt2 of Eq. 1 with the damper force held over the last step" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="stroke" valueReference="6" description="Damper stroke x = z_s - z_c (positive in extension)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="stroke_velocity" valueReference="7" description="Stroke velocity dz_s/dt - dz_c/dt" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="driver_acceleration" valueReference="8" description="Driver body acceleration d2z_b/dt2 (Eq. 1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="cab_acceleration" valueReference="9" description="Cab floor acceleration d2z_c/dt2 of Eq. 1 with the road and the damper force of the last step" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="base_displacement" valueReference="10" description="Road displacement z_0 at the present time (the input's or the generator's)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="m_b" valueReference="11" description="Driver body mass (Table 3)" causality="parameter" variability="fixed" initial="exact">
      <Real start="80" unit="kg"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="k_b" valueReference="12" description="Driver body stiffness (Table 3)" causality="parameter" variability="fixed" initial="exact">
      <Real start="102000" unit="N/m"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="c_b" valueReference="13" description="Driver body damping (Table 3)" causality="parameter" variability="fixed" initial="exact">
      <Real start="560" unit="N.s/m"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="m_s" valueReference="14" description="Seat mass (Table 3)" causality="parameter" variability="fixed" initial="exact">
      <Real start="10" unit="kg"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="k_s" valueReference="15" description="Seat suspension spring between seat and cab (Table 3); the seat's damping is the MR damper's" causality="parameter" variability="fixed" initial="exact">
      <Real start="13160" unit="N/m"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="m_c" valueReference="16" description="Cab mass (Table 3)" causality="parameter" variability="fixed" initial="exact">
      <Real start="205" unit="kg"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="k_c" valueReference="17" description="Cab mount stiffness on the road (Table 3)" causality="parameter" variability="fixed" initial="exact">
      <Real start="20135" unit="N/m"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="c_c" valueReference="18" description="Cab mount damping on the road (Table 3)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1750" unit="N.s/m"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="road_speed" valueReference="19" description="Generator: vehicle speed" causality="parameter" variability="fixed" initial="exact">
      <Real start="1" unit="m/s"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="road_duration" valueReference="20" description="Generator: length in time of the generated road; a step past it is an error" causality="parameter" variability="fixed" initial="exact">
      <Real start="60" unit="s"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="road_rate" valueReference="21" description="Generator: sampling rate of the road (linear in between)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1000" unit="Hz"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="bump_height" valueReference="22" description="Generator: height H of the (H/2)(1 - cos(2 pi v (t - bump_time)/L)) bump added to the road (0 = none, negative = pothole)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="bump_length" valueReference="23" description="Generator: length L of the bump" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.5" unit="m"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="bump_time" valueReference="24" description="Generator: start of the bump" causality="parameter" variability="fixed" initial="exact">
      <Real start="0" unit="s"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="road_class" valueReference="0" description="Generator: ISO 8608 road class, 1 = A ... 4 = D ... 8 = H (G_d(n_0) = 4^(class-1) 16e-6 m3)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="RoadClass" start="4"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="road_seed" valueReference="1" description="Generator: seed of the random phases (NumPy's default_rng(seed): the road of validation/src/mrseat/roads.py, harmonic method)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0" min="0" max="2147483647"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="road_generator" valueReference="0" description="true: the road comes from the built-in seeded ISO 8608 generator; false: from road_displacement and road_velocity" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
