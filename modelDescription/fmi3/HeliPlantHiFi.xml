<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="HeliPlantHiFi" instantiationToken="{f484c010-5644-5037-7f2d-2f29ac7803ec}" description="Higher-fidelity model-scaled helicopter (X-Cell 60, Gavrilets 2003): HeliPlant&apos;s rigid body and rotor plus tip-path-plane flapping dynamics, thrust lags and limits, fuselage drag with wind and gusts, sensor noise and latency, each switchable" author="HeliFMU" version="0.1.0" generationTool="HeliFMU fmi3" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="heli_plant_hifi" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" needsCompletedIntegratorStep="false"/>
  <CoSimulation modelIdentifier="heli_plant_hifi" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" maxOutputDerivativeOrder="1" providesIntermediateUpdate="true" hasEventMode="false"/>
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
  <TypeDefinitions>
    <Float64Type name="m" unit="m"/>
    <Float64Type name="m/s" unit="m/s"/>
    <Float64Type name="m/s2" unit="m/s2"/>
    <Float64Type name="N/s" unit="N/s"/>
    <Float64Type name="m2" unit="m2"/>
    <Float64Type name="rad" unit="rad"/>
    <Float64Type name="rad/s" unit="rad/s"/>
    <Float64Type name="rad/s2" unit="rad/s2"/>
    <Float64Type name="s" unit="s"/>
    <Float64Type name="1/s" unit="1/s"/>
    <Float64Type name="kg" unit="kg"/>
    <Float64Type name="kg/m3" unit="kg/m3"/>
    <Float64Type name="kg.m2" unit="kg.m2"/>
    <Float64Type name="N" unit="N"/>
    <Float64Type name="N.m" unit="N.m"/>
    <Float64Type name="N.m/rad" unit="N.m/rad"/>
  </TypeDefinitions>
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
    <Float64 name="time" valueReference="999999" description="Simulation time" causality="independent" variability="continuous" declaredType="s"/>
    <Float64 name="m" valueReference="0" description="mass m" causality="parameter" variability="fixed" initial="exact" declaredType="kg" start="8.2"/>
    <Float64 name="J_x" valueReference="1" description="roll moment of inertia J_x" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" start="0.18"/>
    <Float64 name="J_y" valueReference="2" description="pitch moment of inertia J_y" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" start="0.34"/>
    <Float64 name="J_z" valueReference="3" description="yaw moment of inertia J_z" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" start="0.28"/>
    <Float64 name="g" valueReference="4" description="gravitational acceleration g" causality="parameter" variability="fixed" initial="exact" declaredType="m/s2" start="9.81"/>
    <Float64 name="h_m" valueReference="5" description="main-rotor hub above the c.g. h_m" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.235"/>
    <Float64 name="l_m" valueReference="6" description="main-rotor hub ahead of the c.g. l_m" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0"/>
    <Float64 name="h_t" valueReference="7" description="tail rotor above the c.g. h_t" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.08"/>
    <Float64 name="l_t" valueReference="8" description="tail rotor behind the c.g. l_t" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.91"/>
    <Float64 name="L_b" valueReference="9" description="hub torsional stiffness, roll, L_b" causality="parameter" variability="fixed" initial="exact" declaredType="N.m/rad" start="54.0"/>
    <Float64 name="M_a" valueReference="10" description="hub torsional stiffness, pitch, M_a" causality="parameter" variability="fixed" initial="exact" declaredType="N.m/rad" start="54.0"/>
    <Float64 name="C_m" valueReference="11" description="main-rotor torque coefficient C_m of (7) [N^-0.5 m]" causality="parameter" variability="fixed" initial="exact" start="0.002785"/>
    <Float64 name="D_m" valueReference="12" description="main-rotor profile torque D_m of (7)" causality="parameter" variability="fixed" initial="exact" declaredType="N.m" start="4.289"/>
    <Float64 name="C_t" valueReference="13" description="tail-rotor torque coefficient C_t of (7) [N^-0.5 m]" causality="parameter" variability="fixed" initial="exact" start="0.003563"/>
    <Float64 name="D_t" valueReference="14" description="tail-rotor profile torque D_t of (7)" causality="parameter" variability="fixed" initial="exact" declaredType="N.m" start="0.03687"/>
    <Float64 name="p0_x" valueReference="15" description="initial position x, earth frame" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="5.0"/>
    <Float64 name="p0_y" valueReference="16" description="initial position y, earth frame" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="5.0"/>
    <Float64 name="p0_z" valueReference="17" description="initial position z (up), earth frame" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0"/>
    <Float64 name="v0_x" valueReference="18" description="initial velocity x, earth frame" causality="parameter" variability="fixed" initial="exact" declaredType="m/s" start="0.0"/>
    <Float64 name="v0_y" valueReference="19" description="initial velocity y, earth frame" causality="parameter" variability="fixed" initial="exact" declaredType="m/s" start="0.0"/>
    <Float64 name="v0_z" valueReference="20" description="initial velocity z, earth frame" causality="parameter" variability="fixed" initial="exact" declaredType="m/s" start="0.0"/>
    <Float64 name="omega0_x" valueReference="21" description="initial body rate x" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s" start="0.0"/>
    <Float64 name="omega0_y" valueReference="22" description="initial body rate y" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s" start="0.0"/>
    <Float64 name="omega0_z" valueReference="23" description="initial body rate z" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s" start="0.0"/>
    <Float64 name="phi0" valueReference="24" description="initial roll (ZYX Euler)" causality="parameter" variability="fixed" initial="exact" declaredType="rad" start="0.0"/>
    <Float64 name="theta0" valueReference="25" description="initial pitch (ZYX Euler)" causality="parameter" variability="fixed" initial="exact" declaredType="rad" start="0.0"/>
    <Float64 name="psi0" valueReference="26" description="initial yaw (ZYX Euler)" causality="parameter" variability="fixed" initial="exact" declaredType="rad" start="0.0"/>
    <Float64 name="mass_drop_time" valueReference="27" description="time of the mass drop" causality="parameter" variability="fixed" initial="exact" declaredType="s" start="30.0"/>
    <Float64 name="mass_drop_fraction" valueReference="28" description="fraction of m lost at mass_drop_time (0 disables) [1]" causality="parameter" variability="fixed" initial="exact" start="0.4"/>
    <Float64 name="solver_step" valueReference="29" description="largest RK4 substep inside doStep" causality="parameter" variability="fixed" initial="exact" declaredType="s" start="0.001"/>
    <Float64 name="T_m" valueReference="100" description="main-rotor thrust T_m" causality="input" variability="continuous" intermediateUpdate="true" declaredType="N" start="80.442"/>
    <Float64 name="T_t" valueReference="101" description="tail-rotor thrust T_t" causality="input" variability="continuous" intermediateUpdate="true" declaredType="N" start="6.921"/>
    <Float64 name="a_s" valueReference="102" description="longitudinal flapping angle a_s" causality="input" variability="continuous" intermediateUpdate="true" declaredType="rad" start="0.0"/>
    <Float64 name="b_s" valueReference="103" description="lateral flapping angle b_s" causality="input" variability="continuous" intermediateUpdate="true" declaredType="rad" start="0.0"/>
    <Float64 name="F_ext_x" valueReference="104" description="external force x, earth frame" causality="input" variability="continuous" intermediateUpdate="true" declaredType="N" start="0.0"/>
    <Float64 name="F_ext_y" valueReference="105" description="external force y, earth frame" causality="input" variability="continuous" intermediateUpdate="true" declaredType="N" start="0.0"/>
    <Float64 name="F_ext_z" valueReference="106" description="external force z, earth frame" causality="input" variability="continuous" intermediateUpdate="true" declaredType="N" start="0.0"/>
    <Float64 name="tau_ext_x" valueReference="107" description="external torque x, body frame" causality="input" variability="continuous" intermediateUpdate="true" declaredType="N.m" start="0.0"/>
    <Float64 name="tau_ext_y" valueReference="108" description="external torque y, body frame" causality="input" variability="continuous" intermediateUpdate="true" declaredType="N.m" start="0.0"/>
    <Float64 name="tau_ext_z" valueReference="109" description="external torque z, body frame" causality="input" variability="continuous" intermediateUpdate="true" declaredType="N.m" start="0.0"/>
    <Float64 name="p_x" valueReference="200" description="position x, earth frame" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <Float64 name="p_y" valueReference="201" description="position y, earth frame" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <Float64 name="p_z" valueReference="202" description="position z (up), earth frame" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <Float64 name="v_x" valueReference="203" description="velocity x, earth frame" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <Float64 name="v_y" valueReference="204" description="velocity y, earth frame" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <Float64 name="v_z" valueReference="205" description="velocity z, earth frame" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <Float64 name="R_11" valueReference="206" description="rotation body to earth, row 1 column 1" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="R_12" valueReference="207" description="rotation body to earth, row 1 column 2" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="R_13" valueReference="208" description="rotation body to earth, row 1 column 3" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="R_21" valueReference="209" description="rotation body to earth, row 2 column 1" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="R_22" valueReference="210" description="rotation body to earth, row 2 column 2" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="R_23" valueReference="211" description="rotation body to earth, row 2 column 3" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="R_31" valueReference="212" description="rotation body to earth, row 3 column 1" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="R_32" valueReference="213" description="rotation body to earth, row 3 column 2" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="R_33" valueReference="214" description="rotation body to earth, row 3 column 3" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="omega_x" valueReference="215" description="body angular velocity x" causality="output" variability="continuous" initial="calculated" declaredType="rad/s"/>
    <Float64 name="omega_y" valueReference="216" description="body angular velocity y" causality="output" variability="continuous" initial="calculated" declaredType="rad/s"/>
    <Float64 name="omega_z" valueReference="217" description="body angular velocity z" causality="output" variability="continuous" initial="calculated" declaredType="rad/s"/>
    <Float64 name="phi" valueReference="218" description="roll angle (ZYX Euler), for plots" causality="output" variability="continuous" initial="calculated" declaredType="rad"/>
    <Float64 name="theta" valueReference="219" description="pitch angle (ZYX Euler), for plots" causality="output" variability="continuous" initial="calculated" declaredType="rad"/>
    <Float64 name="psi" valueReference="220" description="yaw angle (ZYX Euler), for plots" causality="output" variability="continuous" initial="calculated" declaredType="rad"/>
    <Float64 name="mass" valueReference="221" description="current mass (after the mass drop m (1 - mass_drop_fraction))" causality="output" variability="continuous" initial="calculated" declaredType="kg"/>
    <Float64 name="q_w" valueReference="240" description="attitude quaternion w (state; R = R(q/|q|))" causality="local" variability="continuous" initial="calculated"/>
    <Float64 name="q_x" valueReference="241" description="attitude quaternion x (state; R = R(q/|q|))" causality="local" variability="continuous" initial="calculated"/>
    <Float64 name="q_y" valueReference="242" description="attitude quaternion y (state; R = R(q/|q|))" causality="local" variability="continuous" initial="calculated"/>
    <Float64 name="q_z" valueReference="243" description="attitude quaternion z (state; R = R(q/|q|))" causality="local" variability="continuous" initial="calculated"/>
    <Float64 name="der(p_x)" valueReference="300" description="derivative of p_x" causality="local" variability="continuous" initial="calculated" declaredType="m/s" derivative="200"/>
    <Float64 name="der(p_y)" valueReference="301" description="derivative of p_y" causality="local" variability="continuous" initial="calculated" declaredType="m/s" derivative="201"/>
    <Float64 name="der(p_z)" valueReference="302" description="derivative of p_z" causality="local" variability="continuous" initial="calculated" declaredType="m/s" derivative="202"/>
    <Float64 name="der(v_x)" valueReference="303" description="derivative of v_x" causality="local" variability="continuous" initial="calculated" declaredType="m/s2" derivative="203"/>
    <Float64 name="der(v_y)" valueReference="304" description="derivative of v_y" causality="local" variability="continuous" initial="calculated" declaredType="m/s2" derivative="204"/>
    <Float64 name="der(v_z)" valueReference="305" description="derivative of v_z" causality="local" variability="continuous" initial="calculated" declaredType="m/s2" derivative="205"/>
    <Float64 name="der(q_w)" valueReference="306" description="derivative of q_w" causality="local" variability="continuous" initial="calculated" declaredType="1/s" derivative="240"/>
    <Float64 name="der(q_x)" valueReference="307" description="derivative of q_x" causality="local" variability="continuous" initial="calculated" declaredType="1/s" derivative="241"/>
    <Float64 name="der(q_y)" valueReference="308" description="derivative of q_y" causality="local" variability="continuous" initial="calculated" declaredType="1/s" derivative="242"/>
    <Float64 name="der(q_z)" valueReference="309" description="derivative of q_z" causality="local" variability="continuous" initial="calculated" declaredType="1/s" derivative="243"/>
    <Float64 name="der(omega_x)" valueReference="315" description="derivative of omega_x" causality="local" variability="continuous" initial="calculated" declaredType="rad/s2" derivative="215"/>
    <Float64 name="der(omega_y)" valueReference="316" description="derivative of omega_y" causality="local" variability="continuous" initial="calculated" declaredType="rad/s2" derivative="216"/>
    <Float64 name="der(omega_z)" valueReference="317" description="derivative of omega_z" causality="local" variability="continuous" initial="calculated" declaredType="rad/s2" derivative="217"/>
    <Float64 name="rho" valueReference="30" description="air density rho (Gavrilets 2003)" causality="parameter" variability="fixed" initial="exact" declaredType="kg/m3" start="1.225"/>
    <Float64 name="Omega_mr" valueReference="31" description="main-rotor speed Omega, for tau_e = 16/(gamma_fb Omega)" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s" start="167.0"/>
    <Float64 name="gamma_fb" valueReference="32" description="Lock number of the stabilizer bar gamma_fb [1]" causality="parameter" variability="fixed" initial="exact" start="0.8"/>
    <Float64 name="flap_tau_scale" valueReference="33" description="multiplier of the flapping time constant tau_e = 16/(gamma_fb Omega) = 0.12 s (0 disables the flapping dynamics) [1]" causality="parameter" variability="fixed" initial="exact" start="1.0"/>
    <Float64 name="flap_max" valueReference="34" description="flapping limit |a_s|, |b_s| (0 disables)" causality="parameter" variability="fixed" initial="exact" declaredType="rad" start="0.35"/>
    <Float64 name="tau_T_m" valueReference="35" description="main-rotor thrust lag (Pitt-Peters inflow at hover; 0 disables)" causality="parameter" variability="fixed" initial="exact" declaredType="s" start="0.04"/>
    <Float64 name="tau_T_t" valueReference="36" description="tail-rotor thrust lag (pitch servo; 0 disables)" causality="parameter" variability="fixed" initial="exact" declaredType="s" start="0.02"/>
    <Float64 name="T_m_max" valueReference="37" description="main-rotor thrust limit |T_m| (0 disables)" causality="parameter" variability="fixed" initial="exact" declaredType="N" start="160.0"/>
    <Float64 name="T_t_max" valueReference="38" description="tail-rotor thrust limit |T_t| (0 disables)" causality="parameter" variability="fixed" initial="exact" declaredType="N" start="25.0"/>
    <Float64 name="S_x" valueReference="39" description="fuselage drag area, body x (0 disables)" causality="parameter" variability="fixed" initial="exact" declaredType="m2" start="0.1"/>
    <Float64 name="S_y" valueReference="40" description="fuselage drag area, body y (0 disables)" causality="parameter" variability="fixed" initial="exact" declaredType="m2" start="0.22"/>
    <Float64 name="S_z" valueReference="41" description="fuselage drag area, body z (0 disables)" causality="parameter" variability="fixed" initial="exact" declaredType="m2" start="0.15"/>
    <Float64 name="turb_sigma" valueReference="42" description="gust standard deviation per earth axis (0 disables turbulence)" causality="parameter" variability="fixed" initial="exact" declaredType="m/s" start="0.0"/>
    <Float64 name="turb_tau" valueReference="43" description="gust correlation time (first-order Gauss-Markov)" causality="parameter" variability="fixed" initial="exact" declaredType="s" start="1.0"/>
    <Float64 name="turb_dt" valueReference="44" description="gust sample interval; gusts are constant in between (time events)" causality="parameter" variability="fixed" initial="exact" declaredType="s" start="0.01"/>
    <Int32 name="turb_seed" valueReference="45" description="seed of the gust sequence" causality="parameter" variability="fixed" initial="exact" min="0" max="2147483647" start="1"/>
    <Float64 name="noise_p" valueReference="46" description="position noise standard deviation (Co-Simulation only; 0 disables)" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0"/>
    <Float64 name="noise_v" valueReference="47" description="velocity noise standard deviation (Co-Simulation only; 0 disables)" causality="parameter" variability="fixed" initial="exact" declaredType="m/s" start="0.0"/>
    <Float64 name="noise_att" valueReference="48" description="attitude noise standard deviation, R exp(delta^x) (Co-Simulation only; 0 disables)" causality="parameter" variability="fixed" initial="exact" declaredType="rad" start="0.0"/>
    <Float64 name="noise_omega" valueReference="49" description="body-rate noise standard deviation (Co-Simulation only; 0 disables)" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s" start="0.0"/>
    <Float64 name="latency" valueReference="50" description="output latency, quantised to communication points (Co-Simulation only; 0 disables)" causality="parameter" variability="fixed" initial="exact" declaredType="s" start="0.0"/>
    <Int32 name="noise_seed" valueReference="51" description="seed of the sensor noise" causality="parameter" variability="fixed" initial="exact" min="0" max="2147483647" start="2"/>
    <Float64 name="wind_x" valueReference="110" description="wind velocity x, earth frame" causality="input" variability="continuous" intermediateUpdate="true" declaredType="m/s" start="0.0"/>
    <Float64 name="wind_y" valueReference="111" description="wind velocity y, earth frame" causality="input" variability="continuous" intermediateUpdate="true" declaredType="m/s" start="0.0"/>
    <Float64 name="wind_z" valueReference="112" description="wind velocity z (up), earth frame" causality="input" variability="continuous" intermediateUpdate="true" declaredType="m/s" start="0.0"/>
    <Float64 name="gust_x" valueReference="226" description="turbulence gust x, earth frame (piecewise constant)" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <Float64 name="gust_y" valueReference="227" description="turbulence gust y, earth frame (piecewise constant)" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <Float64 name="gust_z" valueReference="228" description="turbulence gust z, earth frame (piecewise constant)" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <Float64 name="a_flap" valueReference="222" description="tip-path-plane flapping a (state; the limited a_s when the flapping dynamics are off)" causality="local" variability="continuous" initial="calculated" declaredType="rad"/>
    <Float64 name="b_flap" valueReference="223" description="tip-path-plane flapping b (state; the limited b_s when the flapping dynamics are off)" causality="local" variability="continuous" initial="calculated" declaredType="rad"/>
    <Float64 name="T_m_rotor" valueReference="224" description="main-rotor thrust acting (state; the limited T_m when its lag is off)" causality="local" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="T_t_rotor" valueReference="225" description="tail-rotor thrust acting (state; the limited T_t when its lag is off)" causality="local" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="der(a_flap)" valueReference="318" description="derivative of a_flap" causality="local" variability="continuous" initial="calculated" declaredType="rad/s" derivative="222"/>
    <Float64 name="der(b_flap)" valueReference="319" description="derivative of b_flap" causality="local" variability="continuous" initial="calculated" declaredType="rad/s" derivative="223"/>
    <Float64 name="der(T_m_rotor)" valueReference="320" description="derivative of T_m_rotor" causality="local" variability="continuous" initial="calculated" declaredType="N/s" derivative="224"/>
    <Float64 name="der(T_t_rotor)" valueReference="321" description="derivative of T_t_rotor" causality="local" variability="continuous" initial="calculated" declaredType="N/s" derivative="225"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="200" dependencies="200" dependenciesKind="constant"/>
    <Output valueReference="201" dependencies="201" dependenciesKind="constant"/>
    <Output valueReference="202" dependencies="202" dependenciesKind="constant"/>
    <Output valueReference="203" dependencies="203" dependenciesKind="constant"/>
    <Output valueReference="204" dependencies="204" dependenciesKind="constant"/>
    <Output valueReference="205" dependencies="205" dependenciesKind="constant"/>
    <Output valueReference="206" dependencies="240 241 242 243"/>
    <Output valueReference="207" dependencies="240 241 242 243"/>
    <Output valueReference="208" dependencies="240 241 242 243"/>
    <Output valueReference="209" dependencies="240 241 242 243"/>
    <Output valueReference="210" dependencies="240 241 242 243"/>
    <Output valueReference="211" dependencies="240 241 242 243"/>
    <Output valueReference="212" dependencies="240 241 242 243"/>
    <Output valueReference="213" dependencies="240 241 242 243"/>
    <Output valueReference="214" dependencies="240 241 242 243"/>
    <Output valueReference="215" dependencies="215" dependenciesKind="constant"/>
    <Output valueReference="216" dependencies="216" dependenciesKind="constant"/>
    <Output valueReference="217" dependencies="217" dependenciesKind="constant"/>
    <Output valueReference="218" dependencies="240 241 242 243"/>
    <Output valueReference="219" dependencies="240 241 242 243"/>
    <Output valueReference="220" dependencies="240 241 242 243"/>
    <Output valueReference="221" dependencies=""/>
    <Output valueReference="226" dependencies=""/>
    <Output valueReference="227" dependencies=""/>
    <Output valueReference="228" dependencies=""/>
    <ContinuousStateDerivative valueReference="300" dependencies="203"/>
    <ContinuousStateDerivative valueReference="301" dependencies="204"/>
    <ContinuousStateDerivative valueReference="302" dependencies="205"/>
    <ContinuousStateDerivative valueReference="303" dependencies="100 101 102 103 104 105 106 203 204 205 240 241 242 243 110 111 112 222 223 224 225"/>
    <ContinuousStateDerivative valueReference="304" dependencies="100 101 102 103 104 105 106 203 204 205 240 241 242 243 110 111 112 222 223 224 225"/>
    <ContinuousStateDerivative valueReference="305" dependencies="100 101 102 103 104 105 106 203 204 205 240 241 242 243 110 111 112 222 223 224 225"/>
    <ContinuousStateDerivative valueReference="306" dependencies="215 216 217 240 241 242 243"/>
    <ContinuousStateDerivative valueReference="307" dependencies="215 216 217 240 241 242 243"/>
    <ContinuousStateDerivative valueReference="308" dependencies="215 216 217 240 241 242 243"/>
    <ContinuousStateDerivative valueReference="309" dependencies="215 216 217 240 241 242 243"/>
    <ContinuousStateDerivative valueReference="315" dependencies="100 101 102 103 107 108 109 215 216 217 222 223 224 225"/>
    <ContinuousStateDerivative valueReference="316" dependencies="100 101 102 103 107 108 109 215 216 217 222 223 224 225"/>
    <ContinuousStateDerivative valueReference="317" dependencies="100 101 102 103 107 108 109 215 216 217 222 223 224 225"/>
    <ContinuousStateDerivative valueReference="318" dependencies="102 222"/>
    <ContinuousStateDerivative valueReference="319" dependencies="103 223"/>
    <ContinuousStateDerivative valueReference="320" dependencies="100 224"/>
    <ContinuousStateDerivative valueReference="321" dependencies="101 225"/>
    <InitialUnknown valueReference="200" dependencies="15"/>
    <InitialUnknown valueReference="201" dependencies="16"/>
    <InitialUnknown valueReference="202" dependencies="17"/>
    <InitialUnknown valueReference="203" dependencies="18"/>
    <InitialUnknown valueReference="204" dependencies="19"/>
    <InitialUnknown valueReference="205" dependencies="20"/>
    <InitialUnknown valueReference="206" dependencies="25 26"/>
    <InitialUnknown valueReference="207" dependencies="24 25 26"/>
    <InitialUnknown valueReference="208" dependencies="24 25 26"/>
    <InitialUnknown valueReference="209" dependencies="25 26"/>
    <InitialUnknown valueReference="210" dependencies="24 25 26"/>
    <InitialUnknown valueReference="211" dependencies="24 25 26"/>
    <InitialUnknown valueReference="212" dependencies="25"/>
    <InitialUnknown valueReference="213" dependencies="24 25"/>
    <InitialUnknown valueReference="214" dependencies="24 25"/>
    <InitialUnknown valueReference="215" dependencies="21"/>
    <InitialUnknown valueReference="216" dependencies="22"/>
    <InitialUnknown valueReference="217" dependencies="23"/>
    <InitialUnknown valueReference="218" dependencies="24 25"/>
    <InitialUnknown valueReference="219" dependencies="25"/>
    <InitialUnknown valueReference="220" dependencies="25 26"/>
    <InitialUnknown valueReference="221" dependencies="0 27 28"/>
    <InitialUnknown valueReference="240" dependencies="24 25 26"/>
    <InitialUnknown valueReference="241" dependencies="24 25 26"/>
    <InitialUnknown valueReference="242" dependencies="24 25 26"/>
    <InitialUnknown valueReference="243" dependencies="24 25 26"/>
    <InitialUnknown valueReference="300"/>
    <InitialUnknown valueReference="301"/>
    <InitialUnknown valueReference="302"/>
    <InitialUnknown valueReference="303"/>
    <InitialUnknown valueReference="304"/>
    <InitialUnknown valueReference="305"/>
    <InitialUnknown valueReference="306"/>
    <InitialUnknown valueReference="307"/>
    <InitialUnknown valueReference="308"/>
    <InitialUnknown valueReference="309"/>
    <InitialUnknown valueReference="315"/>
    <InitialUnknown valueReference="316"/>
    <InitialUnknown valueReference="317"/>
    <InitialUnknown valueReference="226" dependencies="42 45"/>
    <InitialUnknown valueReference="227" dependencies="42 45"/>
    <InitialUnknown valueReference="228" dependencies="42 45"/>
    <InitialUnknown valueReference="222"/>
    <InitialUnknown valueReference="223"/>
    <InitialUnknown valueReference="224"/>
    <InitialUnknown valueReference="225"/>
    <InitialUnknown valueReference="318"/>
    <InitialUnknown valueReference="319"/>
    <InitialUnknown valueReference="320"/>
    <InitialUnknown valueReference="321"/>
  </ModelStructure>
</fmiModelDescription>
