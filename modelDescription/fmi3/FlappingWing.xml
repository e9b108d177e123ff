<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="FlappingWing" instantiationToken="{ea4e64c5-4678-37c0-9c08-a4f5a66de6dd}" description="Flapping-wing micro air vehicle (Madangopal, Khan, Agrawal 2005): crank-driven four-bar wings, rigid-link dynamics, DeLaurier strip aerodynamics, tension springs" version="0.1.0" license="MIT OR Apache-2.0" generationTool="flapping-wing 0.1.0" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="FlappingWing" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" needsCompletedIntegratorStep="false" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="FlappingWing" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
      <DisplayUnit name="deg/s2" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/m">
      <BaseUnit m="-1" rad="1"/>
      <DisplayUnit name="deg/m" factor="57.29577951308232"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m2/s">
      <BaseUnit m="2" s="-1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
      <DisplayUnit name="g" factor="1000"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="Angle.deg" quantity="Angle" unit="rad" displayUnit="deg"/>
    <Float64Type name="AngularVelocity" quantity="AngularVelocity" unit="rad/s"/>
    <Float64Type name="AngularVelocity.rpm" quantity="AngularVelocity" unit="rad/s" displayUnit="rpm"/>
    <Float64Type name="AngularAcceleration" quantity="AngularAcceleration" unit="rad/s2"/>
    <Float64Type name="TwistRate.deg/m" quantity="TwistRate" unit="rad/m" displayUnit="deg/m"/>
    <Float64Type name="Frequency" quantity="Frequency" unit="Hz"/>
    <Float64Type name="Length" quantity="Length" unit="m"/>
    <Float64Type name="Velocity" quantity="Velocity" unit="m/s"/>
    <Float64Type name="Acceleration" quantity="Acceleration" unit="m/s2"/>
    <Float64Type name="KinematicViscosity" quantity="KinematicViscosity" unit="m2/s"/>
    <Float64Type name="Mass" quantity="Mass" unit="kg"/>
    <Float64Type name="Density" quantity="Density" unit="kg/m3"/>
    <Float64Type name="MomentOfInertia" quantity="MomentOfInertia" unit="kg.m2"/>
    <Float64Type name="Force" quantity="Force" unit="N"/>
    <Float64Type name="TranslationalSpringConstant" quantity="TranslationalSpringConstant" unit="N/m"/>
    <Float64Type name="Torque" quantity="Torque" unit="N.m"/>
    <Float64Type name="RotationalSpringConstant" quantity="RotationalSpringConstant" unit="N.m/rad"/>
    <Float64Type name="Power" quantity="Power" unit="W"/>
    <Float64Type name="Energy" quantity="Energy" unit="J"/>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Informational messages: initialisation, steps, resets"/>
    <Category name="logStatusWarning" description="Calls that return fmi3Warning"/>
    <Category name="logStatusDiscard" description="Calls that return fmi3Discard (failed integration)"/>
    <Category name="logStatusError" description="Calls that return fmi3Error"/>
    <Category name="logStatusFatal" description="Calls that return fmi3Fatal (a caught panic)"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="1000" description="Simulation time [s]" causality="independent" variability="continuous"/>
    <Boolean name="prescribedSpeed" valueReference="200" description="true: crank turns at 2*pi*flappingFrequency from crankAngleStart and loadTorque is the required motor torque; false: crank driven by crankTorque" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="flappingFrequency" valueReference="0" description="Crank (flapping) frequency f of the prescribed-speed drive" causality="parameter" variability="fixed" initial="exact" declaredType="Frequency" min="2.2250738585072014e-308" max="1000" start="3.5"/>
    <Float64 name="crankLength" valueReference="1" description="Crank length l1" causality="parameter" variability="fixed" initial="exact" declaredType="Length" min="2.2250738585072014e-308" max="10" start="0.006"/>
    <Float64 name="couplerLength" valueReference="2" description="Coupler length l2" causality="parameter" variability="fixed" initial="exact" declaredType="Length" min="2.2250738585072014e-308" max="10" start="0.02"/>
    <Float64 name="rockerLength" valueReference="3" description="Rocker length l3 (pivot C to joint B)" causality="parameter" variability="fixed" initial="exact" declaredType="Length" min="2.2250738585072014e-308" max="10" start="0.015"/>
    <Float64 name="wingLength" valueReference="4" description="Wing semi-span l4" causality="parameter" variability="fixed" initial="exact" declaredType="Length" min="2.2250738585072014e-308" max="10" start="0.33"/>
    <Float64 name="pivotX" valueReference="5" description="Lateral offset dx of the right rocker pivot C_R = (dx, dy)" causality="parameter" variability="fixed" initial="exact" declaredType="Length" min="-10" max="10" start="0.015"/>
    <Float64 name="pivotY" valueReference="6" description="Vertical offset dy of the rocker pivots" causality="parameter" variability="fixed" initial="exact" declaredType="Length" min="-10" max="10" start="0.01"/>
    <Float64 name="crankMass" valueReference="7" description="Crank mass m1" causality="parameter" variability="fixed" initial="exact" declaredType="Mass" min="2.2250738585072014e-308" max="100" start="0.0005"/>
    <Float64 name="couplerMass" valueReference="8" description="Coupler mass m2, each side" causality="parameter" variability="fixed" initial="exact" declaredType="Mass" min="2.2250738585072014e-308" max="100" start="0.0005"/>
    <Float64 name="rockerMass" valueReference="9" description="Rocker mass m3, each side" causality="parameter" variability="fixed" initial="exact" declaredType="Mass" min="2.2250738585072014e-308" max="100" start="0.0005"/>
    <Float64 name="wingMass" valueReference="10" description="Wing mass m4, each side" causality="parameter" variability="fixed" initial="exact" declaredType="Mass" min="2.2250738585072014e-308" max="100" start="0.005"/>
    <Float64 name="driveInertia" valueReference="11" description="Motor rotor and gearbox inertia reflected to the crank J_drive" causality="parameter" variability="fixed" initial="exact" declaredType="MomentOfInertia" min="0" max="100" start="0.0001"/>
    <Float64 name="wingChord" valueReference="12" description="Wing chord c" causality="parameter" variability="fixed" initial="exact" declaredType="Length" min="2.2250738585072014e-308" max="10" start="0.16356"/>
    <Float64 name="flightSpeed" valueReference="13" description="Flight speed U" causality="parameter" variability="fixed" initial="exact" declaredType="Velocity" min="2.2250738585072014e-308" max="100" start="5"/>
    <Float64 name="airDensity" valueReference="14" description="Air density rho" causality="parameter" variability="fixed" initial="exact" declaredType="Density" min="0" max="10" start="1.225"/>
    <Float64 name="flappingAxisAngle" valueReference="15" description="Pitch of the flapping axis to the stream theta_a" causality="parameter" variability="fixed" initial="exact" declaredType="Angle.deg" min="-1.5707963267948963" max="1.5707963267948963" start="0.06981317007977318"/>
    <Float64 name="twistRate" valueReference="16" description="Feathering twist rate beta0: theta_d = -beta0*y*cos(crankAngle)" causality="parameter" variability="fixed" initial="exact" declaredType="TwistRate.deg/m" min="-1000" max="1000" start="0.9161826655663914"/>
    <UInt64 name="strips" valueReference="100" description="Number of aerodynamic strips per wing N" causality="structuralParameter" variability="fixed" initial="exact" min="1" max="1000" start="20"/>
    <Float64 name="suctionEfficiency" valueReference="17" description="Leading-edge suction efficiency eta_s" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0.24652"/>
    <Float64 name="springStiffness" valueReference="18" description="Spring stiffness ks (0: no springs)" causality="parameter" variability="fixed" initial="exact" declaredType="TranslationalSpringConstant" min="0" max="1000000" start="0"/>
    <Float64 name="springFreeLength" valueReference="19" description="Spring free length l0" causality="parameter" variability="fixed" initial="exact" declaredType="Length" min="2.2250738585072014e-308" max="10" start="0.04"/>
    <Float64 name="springAttachment" valueReference="20" description="Spring attachment distance r along the wing from the pivot" causality="parameter" variability="fixed" initial="exact" declaredType="Length" min="0" max="10" start="0.04"/>
    <Float64 name="torsionStiffness" valueReference="32" description="Torsion spring stiffness kt at each rocker pivot: torque -kt*(phi - phi0) on the wing (0: no torsion springs)" causality="parameter" variability="fixed" initial="exact" declaredType="RotationalSpringConstant" min="0" max="1000" start="0"/>
    <Float64 name="torsionNeutralRight" valueReference="33" description="Neutral flap angle phi0 of the right wing&apos;s torsion spring" causality="parameter" variability="fixed" initial="exact" declaredType="Angle.deg" min="-3.1415926535897927" max="3.141592653589793" start="0"/>
    <Float64 name="torsionNeutralLeft" valueReference="34" description="Neutral flap angle phi0 of the left wing&apos;s torsion spring" causality="parameter" variability="fixed" initial="exact" declaredType="Angle.deg" min="-3.1415926535897927" max="3.141592653589793" start="0"/>
    <Float64 name="crankAngleStart" valueReference="21" description="Crank angle at the start time" causality="parameter" variability="fixed" initial="exact" declaredType="Angle.deg" min="-1000000" max="1000000" start="0"/>
    <Float64 name="crankSpeedStart" valueReference="22" description="Crank speed at the start time in the torque-driven mode (default 2*pi*f of the default parameters)" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity.rpm" min="-100000" max="100000" start="21.991148575128552"/>
    <Float64 name="zeroLiftAngle" valueReference="23" description="Zero-lift angle alpha0 of the section (camber)" causality="parameter" variability="fixed" initial="exact" declaredType="Angle.deg" min="-1" max="1" start="0"/>
    <Float64 name="meanPitch" valueReference="24" description="Mean pitch of the chord to the flapping axis theta_w" causality="parameter" variability="fixed" initial="exact" declaredType="Angle.deg" min="-3.141592653589793" max="3.141592653589793" start="0"/>
    <Float64 name="crossFlowDrag" valueReference="25" description="Post-stall cross-flow drag coefficient Cdcf" causality="parameter" variability="fixed" initial="exact" min="0" max="5" start="1.98"/>
    <Float64 name="stallAngleMin" valueReference="26" description="Lower stall limit of the leading-edge angle of attack" causality="parameter" variability="fixed" initial="exact" declaredType="Angle.deg" min="-1000" max="1000" start="-0.22689280275926285"/>
    <Float64 name="stallAngleMax" valueReference="27" description="Upper stall limit of the leading-edge angle of attack" causality="parameter" variability="fixed" initial="exact" declaredType="Angle.deg" min="-1000" max="1000" start="0.22689280275926285"/>
    <Float64 name="separatedApparentMass" valueReference="28" description="Factor on the apparent-mass force in separated flow" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0.5"/>
    <Float64 name="gravity" valueReference="29" description="Gravitational acceleration g" causality="parameter" variability="fixed" initial="exact" declaredType="Acceleration" min="0" max="100" start="9.81"/>
    <Float64 name="kinematicViscosity" valueReference="30" description="Kinematic viscosity of air nu (skin-friction Reynolds number)" causality="parameter" variability="fixed" initial="exact" declaredType="KinematicViscosity" min="2.2250738585072014e-308" max="1" start="1.5e-5"/>
    <Float64 name="frictionCoefficient" valueReference="31" description="Skin-friction drag coefficient Cdf, in [0, 1]; 0 (the start): computed as 0.89/(log10 Re)^2.58, Re = U*c/nu" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0"/>
    <Float64 name="crankTorque" valueReference="40" description="Motor torque applied to the crank (torque-driven mode; ignored when prescribedSpeed); start: the constant-speed mean load torque of the defaults" causality="input" variability="continuous" declaredType="Torque" start="0.0627"/>
    <Float64 name="crankAngle" valueReference="50" description="Crank angle t1, continuous (not wrapped to one turn)" causality="output" variability="continuous" initial="calculated" declaredType="Angle.deg"/>
    <Float64 name="crankSpeed" valueReference="51" description="Crank speed" causality="output" variability="continuous" initial="calculated" declaredType="AngularVelocity.rpm"/>
    <Float64 name="crankAcceleration" valueReference="52" description="Crank acceleration" causality="output" variability="continuous" initial="calculated" declaredType="AngularAcceleration"/>
    <Float64 name="couplerAngleRight" valueReference="53" description="Right coupler angle t2" causality="output" variability="continuous" initial="calculated" declaredType="Angle.deg"/>
    <Float64 name="rockerAngleRight" valueReference="54" description="Right rocker angle t3" causality="output" variability="continuous" initial="calculated" declaredType="Angle.deg"/>
    <Float64 name="couplerAngleLeft" valueReference="55" description="Left coupler angle t4" causality="output" variability="continuous" initial="calculated" declaredType="Angle.deg"/>
    <Float64 name="rockerAngleLeft" valueReference="56" description="Left rocker angle t5" causality="output" variability="continuous" initial="calculated" declaredType="Angle.deg"/>
    <Float64 name="flapAngleRight" valueReference="57" description="Right flap angle phi_R (tip up positive)" causality="output" variability="continuous" initial="calculated" declaredType="Angle.deg"/>
    <Float64 name="flapAngleLeft" valueReference="58" description="Left flap angle phi_L (tip up positive)" causality="output" variability="continuous" initial="calculated" declaredType="Angle.deg"/>
    <Float64 name="lift" valueReference="59" description="Total lift of both wings" causality="output" variability="continuous" initial="calculated" declaredType="Force"/>
    <Float64 name="thrust" valueReference="60" description="Total thrust of both wings" causality="output" variability="continuous" initial="calculated" declaredType="Force"/>
    <Float64 name="liftRight" valueReference="61" description="Lift of the right wing" causality="output" variability="continuous" initial="calculated" declaredType="Force"/>
    <Float64 name="liftLeft" valueReference="62" description="Lift of the left wing" causality="output" variability="continuous" initial="calculated" declaredType="Force"/>
    <Float64 name="thrustRight" valueReference="63" description="Thrust of the right wing" causality="output" variability="continuous" initial="calculated" declaredType="Force"/>
    <Float64 name="thrustLeft" valueReference="64" description="Thrust of the left wing" causality="output" variability="continuous" initial="calculated" declaredType="Force"/>
    <Float64 name="aeroTorque" valueReference="65" description="Aerodynamic load torque at the crank" causality="output" variability="continuous" initial="calculated" declaredType="Torque"/>
    <Float64 name="springTorque" valueReference="66" description="Load torque of the tension and torsion springs at the crank" causality="output" variability="continuous" initial="calculated" declaredType="Torque"/>
    <Float64 name="inertiaTorque" valueReference="67" description="Inertia load torque at the crank (D + J_drive)*t1dd + C*t1d^2" causality="output" variability="continuous" initial="calculated" declaredType="Torque"/>
    <Float64 name="gravityTorque" valueReference="68" description="Gravity load torque at the crank" causality="output" variability="continuous" initial="calculated" declaredType="Torque"/>
    <Float64 name="loadTorque" valueReference="69" description="Total load torque the motor must supply at the crank (equals crankTorque when torque-driven)" causality="output" variability="continuous" initial="calculated" declaredType="Torque"/>
    <Float64 name="crankPower" valueReference="70" description="Power delivered at the crank, loadTorque*crankSpeed" causality="output" variability="continuous" initial="calculated" declaredType="Power"/>
    <Float64 name="aeroPower" valueReference="71" description="Power the flapping wings deliver to the air" causality="output" variability="continuous" initial="calculated" declaredType="Power"/>
    <Float64 name="kineticEnergy" valueReference="72" description="Kinetic energy of links and drive" causality="output" variability="continuous" initial="calculated" declaredType="Energy"/>
    <Float64 name="potentialEnergy" valueReference="73" description="Gravity potential energy (zero at O) plus tension and torsion spring energy" causality="output" variability="continuous" initial="calculated" declaredType="Energy"/>
    <Float64 name="crankWork" valueReference="74" description="Work done at the crank since the start, integral of crankTorque*crankSpeed (prescribed speed: loadTorque*crankSpeed)" causality="output" variability="continuous" initial="calculated" declaredType="Energy"/>
    <Float64 name="aeroWork" valueReference="75" description="Work done on the air since the start, integral of aeroPower" causality="output" variability="continuous" initial="calculated" declaredType="Energy"/>
    <Float64 name="der(crankAngle)" valueReference="80" description="Derivative of crankAngle: crankSpeed (prescribed speed: 2*pi*flappingFrequency)" causality="local" variability="continuous" initial="calculated" declaredType="AngularVelocity" derivative="50"/>
    <Float64 name="der(crankSpeed)" valueReference="81" description="Derivative of crankSpeed: crankAcceleration (prescribed speed: 0)" causality="local" variability="continuous" initial="calculated" declaredType="AngularAcceleration" derivative="51"/>
    <Float64 name="der(crankWork)" valueReference="82" description="Derivative of crankWork: crankTorque*crankSpeed (prescribed speed: crankPower)" causality="local" variability="continuous" initial="calculated" declaredType="Power" derivative="74"/>
    <Float64 name="der(aeroWork)" valueReference="83" description="Derivative of aeroWork: aeroPower" causality="local" variability="continuous" initial="calculated" declaredType="Power" derivative="75"/>
    <Float64 name="stripSpan" valueReference="300" description="Mid-span station y of each strip from the flapping axis, root to tip (both wings)" causality="output" variability="continuous" initial="calculated" declaredType="Length">
      <Dimension valueReference="100"/>
    </Float64>
    <Float64 name="stripLiftRight" valueReference="301" description="Lift of each strip of the right wing, root to tip (sums to liftRight)" causality="output" variability="continuous" initial="calculated" declaredType="Force">
      <Dimension valueReference="100"/>
    </Float64>
    <Float64 name="stripLiftLeft" valueReference="302" description="Lift of each strip of the left wing, root to tip (sums to liftLeft)" causality="output" variability="continuous" initial="calculated" declaredType="Force">
      <Dimension valueReference="100"/>
    </Float64>
    <Float64 name="stripThrustRight" valueReference="303" description="Thrust of each strip of the right wing, root to tip (sums to thrustRight)" causality="output" variability="continuous" initial="calculated" declaredType="Force">
      <Dimension valueReference="100"/>
    </Float64>
    <Float64 name="stripThrustLeft" valueReference="304" description="Thrust of each strip of the left wing, root to tip (sums to thrustLeft)" causality="output" variability="continuous" initial="calculated" declaredType="Force">
      <Dimension valueReference="100"/>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="50" dependencies="50"/>
    <Output valueReference="51" dependencies="51"/>
    <Output valueReference="52" dependencies="40 50 51"/>
    <Output valueReference="53" dependencies="50"/>
    <Output valueReference="54" dependencies="50"/>
    <Output valueReference="55" dependencies="50"/>
    <Output valueReference="56" dependencies="50"/>
    <Output valueReference="57" dependencies="50"/>
    <Output valueReference="58" dependencies="50"/>
    <Output valueReference="59" dependencies="40 50 51"/>
    <Output valueReference="60" dependencies="40 50 51"/>
    <Output valueReference="61" dependencies="40 50 51"/>
    <Output valueReference="62" dependencies="40 50 51"/>
    <Output valueReference="63" dependencies="40 50 51"/>
    <Output valueReference="64" dependencies="40 50 51"/>
    <Output valueReference="65" dependencies="40 50 51"/>
    <Output valueReference="66" dependencies="50"/>
    <Output valueReference="67" dependencies="40 50 51"/>
    <Output valueReference="68" dependencies="50"/>
    <Output valueReference="69" dependencies="40 50 51"/>
    <Output valueReference="70" dependencies="40 50 51"/>
    <Output valueReference="71" dependencies="40 50 51"/>
    <Output valueReference="72" dependencies="50 51"/>
    <Output valueReference="73" dependencies="50"/>
    <Output valueReference="74" dependencies="74"/>
    <Output valueReference="75" dependencies="75"/>
    <Output valueReference="300" dependencies=""/>
    <Output valueReference="301" dependencies="40 50 51"/>
    <Output valueReference="302" dependencies="40 50 51"/>
    <Output valueReference="303" dependencies="40 50 51"/>
    <Output valueReference="304" dependencies="40 50 51"/>
    <ContinuousStateDerivative valueReference="80" dependencies="51"/>
    <ContinuousStateDerivative valueReference="81" dependencies="40 50 51"/>
    <ContinuousStateDerivative valueReference="82" dependencies="40 50 51"/>
    <ContinuousStateDerivative valueReference="83" dependencies="40 50 51"/>
    <InitialUnknown valueReference="50" dependencies="21"/>
    <InitialUnknown valueReference="51" dependencies="0 22 200"/>
    <InitialUnknown valueReference="52" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="53" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="54" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="55" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="56" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="57" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="58" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="59" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="60" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="61" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="62" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="63" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="64" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="65" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="66" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="67" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="68" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="69" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="70" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="71" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="72" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="73" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="74" dependencies=""/>
    <InitialUnknown valueReference="75" dependencies=""/>
    <InitialUnknown valueReference="80" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="81" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="82" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="83" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="300" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="301" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="302" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="303" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
    <InitialUnknown valueReference="304" dependencies="200 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 100 17 18 19 20 32 33 34 21 22 23 24 25 26 27 28 29 30 31 40"/>
  </ModelStructure>
</fmiModelDescription>
