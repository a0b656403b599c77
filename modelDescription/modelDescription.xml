<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="FlexTrip" guid="{6d23586a-b35f-7173-2e6f-e30b6c9ccdac}" description="Trip mechanism of a 160 A moulded-case circuit breaker pole: electro-thermal-magnetic release physics, current in, forces, temperatures, voltage and trip state out" version="0.1.0" generationTool="flextrip 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="FlexTrip" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="A">
      <BaseUnit A="1"/>
      <DisplayUnit name="kA" factor="0.001" offset="0"/>
    </Unit>
    <Unit name="A2.s">
      <BaseUnit s="1" A="2"/>
      <DisplayUnit name="kA2.s" factor="0.000001" offset="0"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="J/K">
      <BaseUnit kg="1" m="2" s="-2" K="-1"/>
    </Unit>
    <Unit name="K">
      <BaseUnit K="1"/>
      <DisplayUnit name="degC" factor="1" offset="-273.15"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000" offset="0"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
      <DisplayUnit name="mm2" factor="1000000" offset="0"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
      <DisplayUnit name="N/mm" factor="0.001" offset="0"/>
    </Unit>
    <Unit name="Ohm">
      <BaseUnit kg="1" m="2" s="-3" A="-2"/>
      <DisplayUnit name="mOhm" factor="1000" offset="0"/>
    </Unit>
    <Unit name="Ohm.m">
      <BaseUnit kg="1" m="3" s="-3" A="-2"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="N/mm2" factor="0.000001" offset="0"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232" offset="0"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000" offset="0"/>
    </Unit>
    <Unit name="T">
      <BaseUnit kg="1" s="-2" A="-1"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="V/m">
      <BaseUnit kg="1" m="1" s="-3" A="-1"/>
    </Unit>
    <Unit name="V/s">
      <BaseUnit kg="1" m="2" s="-4" A="-1"/>
    </Unit>
    <Unit name="W/K">
      <BaseUnit kg="1" m="2" s="-3" K="-1"/>
    </Unit>
    <Unit name="1/K">
      <BaseUnit K="-1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Acceleration">
      <Real quantity="Acceleration" unit="m/s2"/>
    </SimpleType>
    <SimpleType name="Angle">
      <Real quantity="Angle" unit="rad" displayUnit="deg"/>
    </SimpleType>
    <SimpleType name="ElectricCurrent">
      <Real quantity="ElectricCurrent" unit="A"/>
    </SimpleType>
    <SimpleType name="ElectricPotential">
      <Real quantity="ElectricPotential" unit="V"/>
    </SimpleType>
    <SimpleType name="Energy">
      <Real quantity="Energy" unit="J"/>
    </SimpleType>
    <SimpleType name="Force">
      <Real quantity="Force" unit="N"/>
    </SimpleType>
    <SimpleType name="Length">
      <Real quantity="Length" unit="m" displayUnit="mm"/>
    </SimpleType>
    <SimpleType name="Resistance">
      <Real quantity="Resistance" unit="Ohm"/>
    </SimpleType>
    <SimpleType name="Temperature">
      <Real quantity="ThermodynamicTemperature" unit="K" displayUnit="degC"/>
    </SimpleType>
    <SimpleType name="Time">
      <Real quantity="Time" unit="s"/>
    </SimpleType>
    <SimpleType name="Torque">
      <Real quantity="Torque" unit="N.m"/>
    </SimpleType>
    <SimpleType name="Velocity">
      <Real quantity="Velocity" unit="m/s"/>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Latch release, trips and other discrete events"/>
    <Category name="logStatusWarning" description="Messages with status fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi2Discard"/>
    <Category name="logStatusError" description="Messages with status fmi2Error"/>
    <Category name="logStatusFatal" description="Messages with status fmi2Fatal"/>
    <Category name="logModel" description="The model as built at initialization: the flexible bodies' retained modes and which of them the integrator's steps resolve"/>
    <Category name="logAll" description="All messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="0.1" stepSize="0.0001"/>
  <ModelVariables>
    <ScalarVariable name="current" valueReference="1" description="Instantaneous pole current (AC or DC, either sign)" causality="input" variability="continuous">
      <Real declaredType="ElectricCurrent" unit="A" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="force.holm" valueReference="101" description="Holm constriction repulsion at the closed contacts, Eq. (15), with the contact force F_K of the mechanism (0 when apart)" causality="output" variability="continuous">
      <Real declaredType="Force" unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="force.electromagnet" valueReference="102" description="Armature pull of the magnetic release at the armature's present air gap, Eq. (10)" causality="output" variability="continuous">
      <Real declaredType="Force" unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="force.bimetal" valueReference="103" description="Push of the thermobimetal tip on the trip bar (contact force of the bent cantilever, Eq. (11))" causality="output" variability="continuous">
      <Real declaredType="Force" unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="force.lorentz" valueReference="104" description="Loop (Lorentz) repulsion on the moving contact, Eq. (16), Biot-Savart over the conductor path, referred to K (torque about the pivot / r_K)" causality="output" variability="continuous">
      <Real declaredType="Force" unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="force.electrodynamic" valueReference="105" description="F_ed = F_Holm + F_Lorentz, Eq. (14), at K" causality="output" variability="continuous">
      <Real declaredType="Force" unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="voltage" valueReference="201" description="Voltage across the pole: i (R_path + R_contact + R_bimetal) while closed, arc voltage + path drop while arcing, i R_open when open" causality="output" variability="continuous">
      <Real declaredType="ElectricPotential" unit="V"/>
    </ScalarVariable>
    <ScalarVariable name="resistance" valueReference="202" description="Equivalent pole resistance u/i (for implicit coupling by the master)" causality="output" variability="continuous">
      <Real declaredType="Resistance" unit="Ohm"/>
    </ScalarVariable>
    <ScalarVariable name="i2t" valueReference="203" description="Joule integral of the current since the start" causality="output" variability="continuous">
      <Real unit="A2.s"/>
    </ScalarVariable>
    <ScalarVariable name="temperature.conductor" valueReference="301" description="Temperature of the conductor path (terminals, busbars, heater, contacts)" causality="output" variability="continuous">
      <Real declaredType="Temperature" unit="K" displayUnit="degC"/>
    </ScalarVariable>
    <ScalarVariable name="temperature.bimetal" valueReference="302" description="Temperature of the thermobimetal" causality="output" variability="continuous">
      <Real declaredType="Temperature" unit="K" displayUnit="degC"/>
    </ScalarVariable>
    <ScalarVariable name="temperature.case" valueReference="303" description="Temperature of the moulded case" causality="output" variability="continuous">
      <Real declaredType="Temperature" unit="K" displayUnit="degC"/>
    </ScalarVariable>
    <ScalarVariable name="temperature.handle" valueReference="304" description="Temperature of the operating handle" causality="output" variability="continuous">
      <Real declaredType="Temperature" unit="K" displayUnit="degC"/>
    </ScalarVariable>
    <ScalarVariable name="trip.latched" valueReference="401" description="The latch still holds the cradle" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="trip.tripped" valueReference="402" description="The latch has released (stays true until reset)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="trip.time" valueReference="403" description="Time of latch release; -1 before" causality="output" variability="discrete">
      <Real declaredType="Time" unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="trip.cause" valueReference="404" description="0 none, 1 magnetic, 2 thermal, 3 electrodynamic blow-open only (contacts blown open, latch holding)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="solver.steps" valueReference="501" description="Accepted internal steps since the start (thermal network and mechanism)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="solver.rejected" valueReference="502" description="Rejected internal steps since the start (thermal network and mechanism)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="solver.newton_iterations" valueReference="503" description="Newton iterations of the mechanism integrator since the start" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="contact.angle" valueReference="601" description="Opening angle theta_K of the moving contact about its pivot, 0 = closed" causality="output" variability="continuous">
      <Real declaredType="Angle" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="contact.gap" valueReference="602" description="Distance between the contact surfaces, 0 while touching" causality="output" variability="continuous">
      <Real declaredType="Length" unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="contact.displacement" valueReference="603" description="Displacement S_K of the contact point K from its closed position" causality="output" variability="continuous">
      <Real declaredType="Length" unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="contact.velocity" valueReference="604" description="Speed v_K of the contact point K" causality="output" variability="continuous">
      <Real declaredType="Velocity" unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="contact.acceleration" valueReference="605" description="Magnitude of the acceleration a_K of the contact point K" causality="output" variability="continuous">
      <Real declaredType="Acceleration" unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="contact.torque" valueReference="606" description="Torque M_K of the electrodynamic force on the moving contact about its pivot" causality="output" variability="continuous">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="contact.force" valueReference="607" description="Contact pressure force F_K between fixed and moving contact (0 when apart)" causality="output" variability="continuous">
      <Real declaredType="Force" unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="flex.tip_deflection" valueReference="610" description="Elastic deflection of the contact point K normal to the moving contact arm (0 in rigid mode)" causality="output" variability="continuous">
      <Real declaredType="Length" unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="arc.active" valueReference="701" description="An arc burns between the contacts" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="arc.energy" valueReference="702" description="Arc energy: integral of u i while arcing" causality="output" variability="continuous">
      <Real declaredType="Energy" unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="arc.duration" valueReference="703" description="Total arcing time so far" causality="output" variability="continuous">
      <Real declaredType="Time" unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="rated_current" valueReference="1001" description="Rated current In" causality="parameter" variability="fixed">
      <Real declaredType="ElectricCurrent" unit="A" start="160"/>
    </ScalarVariable>
    <ScalarVariable name="setting.thermal" valueReference="1002" description="Thermal setting Ir as a fraction of In (rms)" causality="parameter" variability="fixed">
      <Real min="0.7" max="1" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="setting.instantaneous" valueReference="1003" description="Instantaneous setting Ii as a multiple of In (rms at 50 Hz)" causality="parameter" variability="fixed">
      <Real min="2" max="20" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="ambient_temperature" valueReference="1004" description="Ambient temperature around the breaker" causality="parameter" variability="tunable">
      <Real declaredType="Temperature" unit="K" displayUnit="degC" min="223.15" max="373.15" start="313.15"/>
    </ScalarVariable>
    <ScalarVariable name="calibration.temperature" valueReference="1005" description="Ambient temperature at which the settings are calibrated (IEC 60947-2: 40 degC)" causality="parameter" variability="fixed">
      <Real declaredType="Temperature" unit="K" displayUnit="degC" min="223.15" max="373.15" start="313.15"/>
    </ScalarVariable>
    <ScalarVariable name="calibration.steady_trip_ratio" valueReference="1006" description="Multiple of Ir at which the bimetal releases in steady state at the calibration temperature" causality="parameter" variability="fixed">
      <Real min="1.05" max="1.3" start="1.175"/>
    </ScalarVariable>
    <ScalarVariable name="contact.xi" valueReference="1011" description="Contact coefficient xi of Eq. (15) (paper: 0.46)" causality="parameter" variability="fixed">
      <Real min="0.05" max="1" start="0.46"/>
    </ScalarVariable>
    <ScalarVariable name="contact.hardness" valueReference="1012" description="Brinell hardness H_B of the contact material (paper: 900 N/mm2)" causality="parameter" variability="fixed">
      <Real unit="Pa" start="900000000"/>
    </ScalarVariable>
    <ScalarVariable name="contact.area" valueReference="1013" description="Apparent contact area S at point K" causality="parameter" variability="fixed">
      <Real unit="m2" start="0.000064"/>
    </ScalarVariable>
    <ScalarVariable name="contact.resistivity" valueReference="1014" description="Resistivity of the contact material (paper: 3e-7 Ohm m)" causality="parameter" variability="fixed">
      <Real unit="Ohm.m" start="0.0000003"/>
    </ScalarVariable>
    <ScalarVariable name="holm.factor" valueReference="1015" description="Calibration factor on the Holm force" causality="parameter" variability="fixed">
      <Real min="0" max="10" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="path.resistance" valueReference="1020" description="Resistance of terminals, busbars and braid at 20 degC" causality="parameter" variability="fixed">
      <Real declaredType="Resistance" unit="Ohm" start="0.00012"/>
    </ScalarVariable>
    <ScalarVariable name="bimetal.resistance" valueReference="1021" description="Resistance of the directly heated bimetal at 20 degC" causality="parameter" variability="fixed">
      <Real declaredType="Resistance" unit="Ohm" min="0" max="1" start="0.00003"/>
    </ScalarVariable>
    <ScalarVariable name="resistance.tempco" valueReference="1022" description="Temperature coefficient of path and bimetal resistance" causality="parameter" variability="fixed">
      <Real unit="1/K" min="0" max="0.01" start="0.0039"/>
    </ScalarVariable>
    <ScalarVariable name="bimetal.width" valueReference="1031" description="Width b of the bimetal strip" causality="parameter" variability="fixed">
      <Real declaredType="Length" unit="m" displayUnit="mm" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="bimetal.thickness" valueReference="1032" description="Thickness delta of the bimetal strip" causality="parameter" variability="fixed">
      <Real declaredType="Length" unit="m" displayUnit="mm" start="0.0015"/>
    </ScalarVariable>
    <ScalarVariable name="bimetal.specific_deflection" valueReference="1033" description="Specific thermal deflection k, Eq. (11)" causality="parameter" variability="fixed">
      <Real unit="1/K" start="0.00002"/>
    </ScalarVariable>
    <ScalarVariable name="bimetal.youngs_modulus" valueReference="1034" description="Young's modulus E of the bimetal strip" causality="parameter" variability="fixed">
      <Real unit="Pa" start="170000000000"/>
    </ScalarVariable>
    <ScalarVariable name="bimetal.flat_temperature" valueReference="1035" description="Temperature at which the strip is flat" causality="parameter" variability="fixed">
      <Real declaredType="Temperature" unit="K" displayUnit="degC" min="173.15" max="473.15" start="293.15"/>
    </ScalarVariable>
    <ScalarVariable name="magnet.turns" valueReference="1050" description="Turns of the release winding (1: the busbar passes once)" causality="parameter" variability="fixed">
      <Real min="1" max="100" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="magnet.pole_area" valueReference="1051" description="Area S of each pole face, Eq. (10)" causality="parameter" variability="fixed">
      <Real unit="m2" start="0.00012"/>
    </ScalarVariable>
    <ScalarVariable name="magnet.iron_length" valueReference="1052" description="Mean iron path length of core and armature" causality="parameter" variability="fixed">
      <Real declaredType="Length" unit="m" displayUnit="mm" start="0.06"/>
    </ScalarVariable>
    <ScalarVariable name="magnet.mu_r" valueReference="1053" description="Initial relative permeability of the iron (paper: 1000)" causality="parameter" variability="fixed">
      <Real min="1" max="1000000" start="1000"/>
    </ScalarVariable>
    <ScalarVariable name="magnet.saturation" valueReference="1054" description="Saturation polarisation of the iron" causality="parameter" variability="fixed">
      <Real unit="T" start="1.8"/>
    </ScalarVariable>
    <ScalarVariable name="thermal.capacity.conductor" valueReference="1060" description="Heat capacity of the conductor node" causality="parameter" variability="fixed">
      <Real unit="J/K" start="280"/>
    </ScalarVariable>
    <ScalarVariable name="thermal.capacity.bimetal" valueReference="1061" description="Heat capacity of the bimetal node" causality="parameter" variability="fixed">
      <Real unit="J/K" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="thermal.capacity.case" valueReference="1062" description="Heat capacity of the case node" causality="parameter" variability="fixed">
      <Real unit="J/K" start="600"/>
    </ScalarVariable>
    <ScalarVariable name="thermal.capacity.handle" valueReference="1063" description="Heat capacity of the handle node" causality="parameter" variability="fixed">
      <Real unit="J/K" start="15"/>
    </ScalarVariable>
    <ScalarVariable name="thermal.conductance.conductor_bimetal" valueReference="1070" description="Conductance heater/conductor to bimetal" causality="parameter" variability="fixed">
      <Real unit="W/K" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="thermal.conductance.conductor_case" valueReference="1071" description="Conductance conductor to case" causality="parameter" variability="fixed">
      <Real unit="W/K" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="thermal.conductance.bimetal_case" valueReference="1072" description="Conductance bimetal to case" causality="parameter" variability="fixed">
      <Real unit="W/K" start="0.005"/>
    </ScalarVariable>
    <ScalarVariable name="thermal.conductance.case_handle" valueReference="1073" description="Conductance case to handle" causality="parameter" variability="fixed">
      <Real unit="W/K" start="0.04"/>
    </ScalarVariable>
    <ScalarVariable name="thermal.to_ambient.conductor" valueReference="1074" description="Conductance conductor to ambient (through the cables)" causality="parameter" variability="fixed">
      <Real unit="W/K" min="0" max="1000" start="0.45"/>
    </ScalarVariable>
    <ScalarVariable name="thermal.to_ambient.case" valueReference="1075" description="Conductance case to ambient" causality="parameter" variability="fixed">
      <Real unit="W/K" min="0" max="1000" start="0.9"/>
    </ScalarVariable>
    <ScalarVariable name="thermal.to_ambient.handle" valueReference="1076" description="Conductance handle to ambient" causality="parameter" variability="fixed">
      <Real unit="W/K" min="0" max="1000" start="0.04"/>
    </ScalarVariable>
    <ScalarVariable name="flexible" valueReference="1100" description="Flexible bodies as in the mechanism model (true: the paper's 'considering structure flexibility'); false makes every body rigid except the bimetal" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="flex.modes" valueReference="1101" description="Retained fixed-interface (Craig-Bampton) modes of every flexible beam (replaces the model file's counts)" causality="parameter" variability="fixed">
      <Integer min="1" max="12" start="4"/>
    </ScalarVariable>
    <ScalarVariable name="solver.rtol" valueReference="1102" description="Relative tolerance of the mechanism integrator's error control" causality="parameter" variability="fixed">
      <Real min="0.0000000001" max="0.01" start="0.000001"/>
    </ScalarVariable>
    <ScalarVariable name="solver.rho_inf" valueReference="1103" description="Spectral radius at infinity of the generalized-alpha integrator (1: no numerical damping; 0.6 damps the vibrations a step does not resolve faster, for about 0.9 x the work of the default 0.8: README, Known limits)" causality="parameter" variability="fixed">
      <Real min="0" max="1" start="0.8"/>
    </ScalarVariable>
    <ScalarVariable name="arc.electrode_voltage" valueReference="1110" description="Sum of anode and cathode falls at the contact roots (DESIGN 5.6: 20 V)" causality="parameter" variability="fixed">
      <Real declaredType="ElectricPotential" unit="V" min="0" max="200" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="arc.column_field" valueReference="1111" description="Field strength of the arc column" causality="parameter" variability="fixed">
      <Real unit="V/m" min="0" max="100000" start="1500"/>
    </ScalarVariable>
    <ScalarVariable name="arc.plate_voltage" valueReference="1112" description="Voltage added by each splitter-plate gap (DESIGN 5.6: 25 V)" causality="parameter" variability="fixed">
      <Real declaredType="ElectricPotential" unit="V" min="0" max="200" start="25"/>
    </ScalarVariable>
    <ScalarVariable name="arc.plates" valueReference="1113" description="Number of splitter-plate gaps the arc is divided into (DESIGN 5.6: 10-12)" causality="parameter" variability="fixed">
      <Integer min="0" max="40" start="12"/>
    </ScalarVariable>
    <ScalarVariable name="arc.time_constant" valueReference="1114" description="Time constant of the first-order lag of the arc voltage" causality="parameter" variability="fixed">
      <Real declaredType="Time" unit="s" min="0.0000001" max="0.01" start="0.00005"/>
    </ScalarVariable>
    <ScalarVariable name="arc.min_gap" valueReference="1115" description="Minimum contact gap for extinction at a current zero" causality="parameter" variability="fixed">
      <Real declaredType="Length" unit="m" displayUnit="mm" min="0" max="0.05" start="0.002"/>
    </ScalarVariable>
    <ScalarVariable name="arc.min_current" valueReference="1116" description="Minimum arc current: no arc below it, re-strike above it through an open pole" causality="parameter" variability="fixed">
      <Real declaredType="ElectricCurrent" unit="A" min="0.001" max="100" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="arc.law" valueReference="1117" description="Arc voltage law: 0 the lagged electrode, column and splitter-plate law (DESIGN 5.6), 1 Modelica OpenerWithArc, u = min(Vmax, V0 + dVdt (t - t_separation)) sign(i) until the current zero (arc.opener.*)" causality="parameter" variability="fixed">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="arc.opener.v0" valueReference="1118" description="OpenerWithArc law: arc voltage V0 at the separation (Modelica: 30 V)" causality="parameter" variability="fixed">
      <Real declaredType="ElectricPotential" unit="V" min="0" max="10000" start="30"/>
    </ScalarVariable>
    <ScalarVariable name="arc.opener.dvdt" valueReference="1119" description="OpenerWithArc law: rise dVdt of the arc voltage (Modelica: 10e3 V/s)" causality="parameter" variability="fixed">
      <Real unit="V/s" start="10000"/>
    </ScalarVariable>
    <ScalarVariable name="arc.opener.vmax" valueReference="1120" description="OpenerWithArc law: largest arc voltage Vmax, at least V0 (Modelica: 60 V)" causality="parameter" variability="fixed">
      <Real declaredType="ElectricPotential" unit="V" min="0" max="10000" start="60"/>
    </ScalarVariable>
    <ScalarVariable name="spring.main.stiffness" valueReference="1201" description="Rate of the main spring J-B (paper: k_main = 14.4 N/mm); replaces the model file's main_spring stiffness" causality="parameter" variability="fixed">
      <Real unit="N/m" start="14400"/>
    </ScalarVariable>
    <ScalarVariable name="spring.main.initial_tension" valueReference="1202" description="Initial tension of the main spring (its tension at the free length; 0 for the default spring, positive for a close-wound one); replaces the model file's main_spring preload" causality="parameter" variability="fixed">
      <Real declaredType="Force" unit="N" min="0" max="1000" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="spring.main.damping" valueReference="1203" description="Damping of the main spring (paper: 1.1e-4 N s/mm)" causality="parameter" variability="fixed">
      <Real unit="N.s/m" min="0" max="100" start="0.11"/>
    </ScalarVariable>
    <ScalarVariable name="spring.contact.stiffness" valueReference="1204" description="Rate of the contact spring between main shaft and contact arm" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="spring.contact.preload" valueReference="1205" description="Contact-spring torque at the arm stop; with the 3 deg over-travel it sets the closed contact force (calibration.contact_force, default 19 N)" causality="parameter" variability="fixed">
      <Real declaredType="Torque" unit="N.m" min="0" max="10" start="0.31448"/>
    </ScalarVariable>
    <ScalarVariable name="calibration.tripbar_gap" valueReference="2001" description="Dial gap between bimetal tip and trip bar, calibrated from Ir" causality="calculatedParameter" variability="fixed">
      <Real declaredType="Length" unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="calibration.armature_preload" valueReference="2002" description="Preload of the armature return spring, calibrated from Ii" causality="calculatedParameter" variability="fixed">
      <Real declaredType="Force" unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="calibration.magnetic_threshold" valueReference="2003" description="Peak current at which the armature moves (sqrt(2) Ii)" causality="calculatedParameter" variability="fixed">
      <Real declaredType="ElectricCurrent" unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="calibration.bimetal_trip_temperature" valueReference="2004" description="Bimetal temperature at which the thermal release acts" causality="calculatedParameter" variability="fixed">
      <Real declaredType="Temperature" unit="K" displayUnit="degC"/>
    </ScalarVariable>
    <ScalarVariable name="calibration.contact_force" valueReference="2005" description="Contact force F_K of the closed mechanism without current (contact-spring over-travel; paper: 19 N)" causality="calculatedParameter" variability="fixed">
      <Real declaredType="Force" unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="bimetal.length" valueReference="2006" description="Free length l of the bimetal strip (geometry of the mechanism model)" causality="calculatedParameter" variability="fixed">
      <Real declaredType="Length" unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="armature.gap" valueReference="2007" description="Each of the two armature air gaps at rest (geometry of the mechanism model)" causality="calculatedParameter" variability="fixed">
      <Real declaredType="Length" unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="calibration.blow_open_current" valueReference="2008" description="Current above which the electrodynamic force reaches half the closed contact force and the mechanism is integrated" causality="calculatedParameter" variability="fixed">
      <Real declaredType="ElectricCurrent" unit="A"/>
    </ScalarVariable>
    <ScalarVariable name="latch.release_force" valueReference="2009" description="Bimetal push on the trip bar at which the latch releases in quasi-static creep (measured on the mechanism: the limit point of the latched creep path)" causality="calculatedParameter" variability="fixed">
      <Real declaredType="Force" unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="latch.release_travel" valueReference="2010" description="Travel of the bimetal tip from first touch of the trip bar to the latch release (measured with latch.release_force)" causality="calculatedParameter" variability="fixed">
      <Real declaredType="Length" unit="m" displayUnit="mm"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="3" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="4" dependencies="" dependenciesKind=""/>
      <Unknown index="5" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="6" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="7" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="8" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="9" dependencies="" dependenciesKind=""/>
      <Unknown index="10" dependencies="" dependenciesKind=""/>
      <Unknown index="11" dependencies="" dependenciesKind=""/>
      <Unknown index="12" dependencies="" dependenciesKind=""/>
      <Unknown index="13" dependencies="" dependenciesKind=""/>
      <Unknown index="14" dependencies="" dependenciesKind=""/>
      <Unknown index="15" dependencies="" dependenciesKind=""/>
      <Unknown index="16" dependencies="" dependenciesKind=""/>
      <Unknown index="17" dependencies="" dependenciesKind=""/>
      <Unknown index="18" dependencies="" dependenciesKind=""/>
      <Unknown index="19" dependencies="" dependenciesKind=""/>
      <Unknown index="20" dependencies="" dependenciesKind=""/>
      <Unknown index="21" dependencies="" dependenciesKind=""/>
      <Unknown index="22" dependencies="" dependenciesKind=""/>
      <Unknown index="23" dependencies="" dependenciesKind=""/>
      <Unknown index="24" dependencies="" dependenciesKind=""/>
      <Unknown index="25" dependencies="" dependenciesKind=""/>
      <Unknown index="26" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="27" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="28" dependencies="" dependenciesKind=""/>
      <Unknown index="29" dependencies="" dependenciesKind=""/>
      <Unknown index="30" dependencies="" dependenciesKind=""/>
      <Unknown index="31" dependencies="" dependenciesKind=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2"/>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
