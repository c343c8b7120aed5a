<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="HeliPlantHiFi" guid="{f484c010-5644-5037-7f2d-2f29ac7803ec}" description="Higher-fidelity model-scaled helicopter (X-Cell 60, Gavrilets 2003): HeliPlant&apos;s rigid body and rotor plus tip-path-plane flapping dynamics, thrust lags and limits, fuselage drag with wind and gusts, sensor noise and latency, each switchable" author="HeliFMU" version="0.1.0" generationTool="HeliFMU fmi2-layer" variableNamingConvention="structured" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="heli_plant_hifi" canGetAndSetFMUstate="true" canSerializeFMUstate="true" completedIntegratorStepNotNeeded="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="heli_plant_hifi" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true" maxOutputDerivativeOrder="1"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="N/s">
      <BaseUnit kg="1" m="1" s="-3"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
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
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Calls that return fmi2Error (always logged)"/>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Calls that return fmi2Discard"/>
    <Category name="logEvents" description="Mode changes and events"/>
    <Category name="logCalls" description="Every FMI function call"/>
    <Category name="logInputs" description="Inputs the model corrected before using them (status OK)"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="60.0" tolerance="1e-6" stepSize="0.001"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="m" valueReference="0" description="mass m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" start="8.2"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="J_x" valueReference="1" description="roll moment of inertia J_x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="0.18"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="J_y" valueReference="2" description="pitch moment of inertia J_y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="0.34"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="J_z" valueReference="3" description="yaw moment of inertia J_z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="0.28"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="g" valueReference="4" description="gravitational acceleration g" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="9.81"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="h_m" valueReference="5" description="main-rotor hub above the c.g. h_m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.235"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="l_m" valueReference="6" description="main-rotor hub ahead of the c.g. l_m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="h_t" valueReference="7" description="tail rotor above the c.g. h_t" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.08"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="l_t" valueReference="8" description="tail rotor behind the c.g. l_t" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.91"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="L_b" valueReference="9" description="hub torsional stiffness, roll, L_b" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" start="54.0"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="M_a" valueReference="10" description="hub torsional stiffness, pitch, M_a" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" start="54.0"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="C_m" valueReference="11" description="main-rotor torque coefficient C_m of (7) [N^-0.5 m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.002785"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="D_m" valueReference="12" description="main-rotor profile torque D_m of (7)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" start="4.289"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="C_t" valueReference="13" description="tail-rotor torque coefficient C_t of (7) [N^-0.5 m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.003563"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="D_t" valueReference="14" description="tail-rotor profile torque D_t of (7)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" start="0.03687"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="p0_x" valueReference="15" description="initial position x, earth frame" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="5.0"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="p0_y" valueReference="16" description="initial position y, earth frame" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="5.0"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="p0_z" valueReference="17" description="initial position z (up), earth frame" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="v0_x" valueReference="18" description="initial velocity x, earth frame" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="v0_y" valueReference="19" description="initial velocity y, earth frame" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="v0_z" valueReference="20" description="initial velocity z, earth frame" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="omega0_x" valueReference="21" description="initial body rate x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="omega0_y" valueReference="22" description="initial body rate y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="omega0_z" valueReference="23" description="initial body rate z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="phi0" valueReference="24" description="initial roll (ZYX Euler)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="theta0" valueReference="25" description="initial pitch (ZYX Euler)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="psi0" valueReference="26" description="initial yaw (ZYX Euler)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="mass_drop_time" valueReference="27" description="time of the mass drop" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="30.0"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="mass_drop_fraction" valueReference="28" description="fraction of m lost at mass_drop_time (0 disables) [1]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.4"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="solver_step" valueReference="29" description="largest RK4 substep inside doStep" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="T_m" valueReference="100" description="main-rotor thrust T_m" causality="input" variability="continuous">
      <Real unit="N" start="80.442"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="T_t" valueReference="101" description="tail-rotor thrust T_t" causality="input" variability="continuous">
      <Real unit="N" start="6.921"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="a_s" valueReference="102" description="longitudinal flapping angle a_s" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="b_s" valueReference="103" description="lateral flapping angle b_s" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="F_ext_x" valueReference="104" description="external force x, earth frame" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="F_ext_y" valueReference="105" description="external force y, earth frame" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="F_ext_z" valueReference="106" description="external force z, earth frame" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="tau_ext_x" valueReference="107" description="external torque x, body frame" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="tau_ext_y" valueReference="108" description="external torque y, body frame" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="tau_ext_z" valueReference="109" description="external torque z, body frame" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="p_x" valueReference="200" description="position x, earth frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="p_y" valueReference="201" description="position y, earth frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="p_z" valueReference="202" description="position z (up), earth frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="v_x" valueReference="203" description="velocity x, earth frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="v_y" valueReference="204" description="velocity y, earth frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 46 -->
    <ScalarVariable name="v_z" valueReference="205" description="velocity z, earth frame" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="R_11" valueReference="206" description="rotation body to earth, row 1 column 1" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="R_12" valueReference="207" description="rotation body to earth, row 1 column 2" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="R_13" valueReference="208" description="rotation body to earth, row 1 column 3" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 50 -->
    <ScalarVariable name="R_21" valueReference="209" description="rotation body to earth, row 2 column 1" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 51 -->
    <ScalarVariable name="R_22" valueReference="210" description="rotation body to earth, row 2 column 2" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 52 -->
    <ScalarVariable name="R_23" valueReference="211" description="rotation body to earth, row 2 column 3" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 53 -->
    <ScalarVariable name="R_31" valueReference="212" description="rotation body to earth, row 3 column 1" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 54 -->
    <ScalarVariable name="R_32" valueReference="213" description="rotation body to earth, row 3 column 2" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 55 -->
    <ScalarVariable name="R_33" valueReference="214" description="rotation body to earth, row 3 column 3" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 56 -->
    <ScalarVariable name="omega_x" valueReference="215" description="body angular velocity x" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 57 -->
    <ScalarVariable name="omega_y" valueReference="216" description="body angular velocity y" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 58 -->
    <ScalarVariable name="omega_z" valueReference="217" description="body angular velocity z" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 59 -->
    <ScalarVariable name="phi" valueReference="218" description="roll angle (ZYX Euler), for plots" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 60 -->
    <ScalarVariable name="theta" valueReference="219" description="pitch angle (ZYX Euler), for plots" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 61 -->
    <ScalarVariable name="psi" valueReference="220" description="yaw angle (ZYX Euler), for plots" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 62 -->
    <ScalarVariable name="mass" valueReference="221" description="current mass (after the mass drop m (1 - mass_drop_fraction))" causality="output" variability="continuous" initial="calculated">
      <Real unit="kg"/>
    </ScalarVariable>
    <!-- 63 -->
    <ScalarVariable name="q_w" valueReference="240" description="attitude quaternion w (state; R = R(q/|q|))" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 64 -->
    <ScalarVariable name="q_x" valueReference="241" description="attitude quaternion x (state; R = R(q/|q|))" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 65 -->
    <ScalarVariable name="q_y" valueReference="242" description="attitude quaternion y (state; R = R(q/|q|))" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 66 -->
    <ScalarVariable name="q_z" valueReference="243" description="attitude quaternion z (state; R = R(q/|q|))" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 67 -->
    <ScalarVariable name="der(p_x)" valueReference="300" description="derivative of p_x" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="41"/>
    </ScalarVariable>
    <!-- 68 -->
    <ScalarVariable name="der(p_y)" valueReference="301" description="derivative of p_y" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="42"/>
    </ScalarVariable>
    <!-- 69 -->
    <ScalarVariable name="der(p_z)" valueReference="302" description="derivative of p_z" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="43"/>
    </ScalarVariable>
    <!-- 70 -->
    <ScalarVariable name="der(v_x)" valueReference="303" description="derivative of v_x" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="44"/>
    </ScalarVariable>
    <!-- 71 -->
    <ScalarVariable name="der(v_y)" valueReference="304" description="derivative of v_y" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="45"/>
    </ScalarVariable>
    <!-- 72 -->
    <ScalarVariable name="der(v_z)" valueReference="305" description="derivative of v_z" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="46"/>
    </ScalarVariable>
    <!-- 73 -->
    <ScalarVariable name="der(q_w)" valueReference="306" description="derivative of q_w" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="63"/>
    </ScalarVariable>
    <!-- 74 -->
    <ScalarVariable name="der(q_x)" valueReference="307" description="derivative of q_x" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="64"/>
    </ScalarVariable>
    <!-- 75 -->
    <ScalarVariable name="der(q_y)" valueReference="308" description="derivative of q_y" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="65"/>
    </ScalarVariable>
    <!-- 76 -->
    <ScalarVariable name="der(q_z)" valueReference="309" description="derivative of q_z" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="66"/>
    </ScalarVariable>
    <!-- 77 -->
    <ScalarVariable name="der(omega_x)" valueReference="315" description="derivative of omega_x" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="56"/>
    </ScalarVariable>
    <!-- 78 -->
    <ScalarVariable name="der(omega_y)" valueReference="316" description="derivative of omega_y" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="57"/>
    </ScalarVariable>
    <!-- 79 -->
    <ScalarVariable name="der(omega_z)" valueReference="317" description="derivative of omega_z" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="58"/>
    </ScalarVariable>
    <!-- 80 -->
    <ScalarVariable name="rho" valueReference="30" description="air density rho (Gavrilets 2003)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" start="1.225"/>
    </ScalarVariable>
    <!-- 81 -->
    <ScalarVariable name="Omega_mr" valueReference="31" description="main-rotor speed Omega, for tau_e = 16/(gamma_fb Omega)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="167.0"/>
    </ScalarVariable>
    <!-- 82 -->
    <ScalarVariable name="gamma_fb" valueReference="32" description="Lock number of the stabilizer bar gamma_fb [1]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.8"/>
    </ScalarVariable>
    <!-- 83 -->
    <ScalarVariable name="flap_tau_scale" valueReference="33" description="multiplier of the flapping time constant tau_e = 16/(gamma_fb Omega) = 0.12 s (0 disables the flapping dynamics) [1]" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.0"/>
    </ScalarVariable>
    <!-- 84 -->
    <ScalarVariable name="flap_max" valueReference="34" description="flapping limit |a_s|, |b_s| (0 disables)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.35"/>
    </ScalarVariable>
    <!-- 85 -->
    <ScalarVariable name="tau_T_m" valueReference="35" description="main-rotor thrust lag (Pitt-Peters inflow at hover; 0 disables)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.04"/>
    </ScalarVariable>
    <!-- 86 -->
    <ScalarVariable name="tau_T_t" valueReference="36" description="tail-rotor thrust lag (pitch servo; 0 disables)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.02"/>
    </ScalarVariable>
    <!-- 87 -->
    <ScalarVariable name="T_m_max" valueReference="37" description="main-rotor thrust limit |T_m| (0 disables)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="160.0"/>
    </ScalarVariable>
    <!-- 88 -->
    <ScalarVariable name="T_t_max" valueReference="38" description="tail-rotor thrust limit |T_t| (0 disables)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="25.0"/>
    </ScalarVariable>
    <!-- 89 -->
    <ScalarVariable name="S_x" valueReference="39" description="fuselage drag area, body x (0 disables)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" start="0.1"/>
    </ScalarVariable>
    <!-- 90 -->
    <ScalarVariable name="S_y" valueReference="40" description="fuselage drag area, body y (0 disables)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" start="0.22"/>
    </ScalarVariable>
    <!-- 91 -->
    <ScalarVariable name="S_z" valueReference="41" description="fuselage drag area, body z (0 disables)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" start="0.15"/>
    </ScalarVariable>
    <!-- 92 -->
    <ScalarVariable name="turb_sigma" valueReference="42" description="gust standard deviation per earth axis (0 disables turbulence)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 93 -->
    <ScalarVariable name="turb_tau" valueReference="43" description="gust correlation time (first-order Gauss-Markov)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="1.0"/>
    </ScalarVariable>
    <!-- 94 -->
    <ScalarVariable name="turb_dt" valueReference="44" description="gust sample interval; gusts are constant in between (time events)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.01"/>
    </ScalarVariable>
    <!-- 95 -->
    <ScalarVariable name="turb_seed" valueReference="45" description="seed of the gust sequence" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1" min="0" max="2147483647"/>
    </ScalarVariable>
    <!-- 96 -->
    <ScalarVariable name="noise_p" valueReference="46" description="position noise standard deviation (Co-Simulation only; 0 disables)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 97 -->
    <ScalarVariable name="noise_v" valueReference="47" description="velocity noise standard deviation (Co-Simulation only; 0 disables)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 98 -->
    <ScalarVariable name="noise_att" valueReference="48" description="attitude noise standard deviation, R exp(delta^x) (Co-Simulation only; 0 disables)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 99 -->
    <ScalarVariable name="noise_omega" valueReference="49" description="body-rate noise standard deviation (Co-Simulation only; 0 disables)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 100 -->
    <ScalarVariable name="latency" valueReference="50" description="output latency, quantised to communication points (Co-Simulation only; 0 disables)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- 101 -->
    <ScalarVariable name="noise_seed" valueReference="51" description="seed of the sensor noise" causality="parameter" variability="fixed" initial="exact">
      <Integer start="2" min="0" max="2147483647"/>
    </ScalarVariable>
    <!-- 102 -->
    <ScalarVariable name="wind_x" valueReference="110" description="wind velocity x, earth frame" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 103 -->
    <ScalarVariable name="wind_y" valueReference="111" description="wind velocity y, earth frame" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 104 -->
    <ScalarVariable name="wind_z" valueReference="112" description="wind velocity z (up), earth frame" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 105 -->
    <ScalarVariable name="gust_x" valueReference="226" description="turbulence gust x, earth frame (piecewise constant)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 106 -->
    <ScalarVariable name="gust_y" valueReference="227" description="turbulence gust y, earth frame (piecewise constant)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 107 -->
    <ScalarVariable name="gust_z" valueReference="228" description="turbulence gust z, earth frame (piecewise constant)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 108 -->
    <ScalarVariable name="a_flap" valueReference="222" description="tip-path-plane flapping a (state; the limited a_s when the flapping dynamics are off)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 109 -->
    <ScalarVariable name="b_flap" valueReference="223" description="tip-path-plane flapping b (state; the limited b_s when the flapping dynamics are off)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 110 -->
    <ScalarVariable name="T_m_rotor" valueReference="224" description="main-rotor thrust acting (state; the limited T_m when its lag is off)" causality="local" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 111 -->
    <ScalarVariable name="T_t_rotor" valueReference="225" description="tail-rotor thrust acting (state; the limited T_t when its lag is off)" causality="local" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 112 -->
    <ScalarVariable name="der(a_flap)" valueReference="318" description="derivative of a_flap" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="108"/>
    </ScalarVariable>
    <!-- 113 -->
    <ScalarVariable name="der(b_flap)" valueReference="319" description="derivative of b_flap" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="109"/>
    </ScalarVariable>
    <!-- 114 -->
    <ScalarVariable name="der(T_m_rotor)" valueReference="320" description="derivative of T_m_rotor" causality="local" variability="continuous" initial="calculated">
      <Real unit="N/s" derivative="110"/>
    </ScalarVariable>
    <!-- 115 -->
    <ScalarVariable name="der(T_t_rotor)" valueReference="321" description="derivative of T_t_rotor" causality="local" variability="continuous" initial="calculated">
      <Real unit="N/s" derivative="111"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="41" dependencies="41" dependenciesKind="constant"/>
      <Unknown index="42" dependencies="42" dependenciesKind="constant"/>
      <Unknown index="43" dependencies="43" dependenciesKind="constant"/>
      <Unknown index="44" dependencies="44" dependenciesKind="constant"/>
      <Unknown index="45" dependencies="45" dependenciesKind="constant"/>
      <Unknown index="46" dependencies="46" dependenciesKind="constant"/>
      <Unknown index="47" dependencies="63 64 65 66"/>
      <Unknown index="48" dependencies="63 64 65 66"/>
      <Unknown index="49" dependencies="63 64 65 66"/>
      <Unknown index="50" dependencies="63 64 65 66"/>
      <Unknown index="51" dependencies="63 64 65 66"/>
      <Unknown index="52" dependencies="63 64 65 66"/>
      <Unknown index="53" dependencies="63 64 65 66"/>
      <Unknown index="54" dependencies="63 64 65 66"/>
      <Unknown index="55" dependencies="63 64 65 66"/>
      <Unknown index="56" dependencies="56" dependenciesKind="constant"/>
      <Unknown index="57" dependencies="57" dependenciesKind="constant"/>
      <Unknown index="58" dependencies="58" dependenciesKind="constant"/>
      <Unknown index="59" dependencies="63 64 65 66"/>
      <Unknown index="60" dependencies="63 64 65 66"/>
      <Unknown index="61" dependencies="63 64 65 66"/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="105" dependencies=""/>
      <Unknown index="106" dependencies=""/>
      <Unknown index="107" dependencies=""/>
    </Outputs>
    <Derivatives>
      <Unknown index="67" dependencies="44"/>
      <Unknown index="68" dependencies="45"/>
      <Unknown index="69" dependencies="46"/>
      <Unknown index="70" dependencies="31 32 33 34 35 36 37 44 45 46 63 64 65 66 102 103 104 108 109 110 111"/>
      <Unknown index="71" dependencies="31 32 33 34 35 36 37 44 45 46 63 64 65 66 102 103 104 108 109 110 111"/>
      <Unknown index="72" dependencies="31 32 33 34 35 36 37 44 45 46 63 64 65 66 102 103 104 108 109 110 111"/>
      <Unknown index="73" dependencies="56 57 58 63 64 65 66"/>
      <Unknown index="74" dependencies="56 57 58 63 64 65 66"/>
      <Unknown index="75" dependencies="56 57 58 63 64 65 66"/>
      <Unknown index="76" dependencies="56 57 58 63 64 65 66"/>
      <Unknown index="77" dependencies="31 32 33 34 38 39 40 56 57 58 108 109 110 111"/>
      <Unknown index="78" dependencies="31 32 33 34 38 39 40 56 57 58 108 109 110 111"/>
      <Unknown index="79" dependencies="31 32 33 34 38 39 40 56 57 58 108 109 110 111"/>
      <Unknown index="112" dependencies="33 108"/>
      <Unknown index="113" dependencies="34 109"/>
      <Unknown index="114" dependencies="31 110"/>
      <Unknown index="115" dependencies="32 111"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="41" dependencies="16"/>
      <Unknown index="42" dependencies="17"/>
      <Unknown index="43" dependencies="18"/>
      <Unknown index="44" dependencies="19"/>
      <Unknown index="45" dependencies="20"/>
      <Unknown index="46" dependencies="21"/>
      <Unknown index="47" dependencies="26 27"/>
      <Unknown index="48" dependencies="25 26 27"/>
      <Unknown index="49" dependencies="25 26 27"/>
      <Unknown index="50" dependencies="26 27"/>
      <Unknown index="51" dependencies="25 26 27"/>
      <Unknown index="52" dependencies="25 26 27"/>
      <Unknown index="53" dependencies="26"/>
      <Unknown index="54" dependencies="25 26"/>
      <Unknown index="55" dependencies="25 26"/>
      <Unknown index="56" dependencies="22"/>
      <Unknown index="57" dependencies="23"/>
      <Unknown index="58" dependencies="24"/>
      <Unknown index="59" dependencies="25 26"/>
      <Unknown index="60" dependencies="26"/>
      <Unknown index="61" dependencies="26 27"/>
      <Unknown index="62" dependencies="1 28 29"/>
      <Unknown index="63" dependencies="25 26 27"/>
      <Unknown index="64" dependencies="25 26 27"/>
      <Unknown index="65" dependencies="25 26 27"/>
      <Unknown index="66" dependencies="25 26 27"/>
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
      <Unknown index="105" dependencies="92 95"/>
      <Unknown index="106" dependencies="92 95"/>
      <Unknown index="107" dependencies="92 95"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
