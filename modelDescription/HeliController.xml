<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="HeliController" guid="{f34923ae-b0fe-f48c-688b-48ca0182f6df}" description="Adaptive hierarchical trajectory-tracking controller for a model-scaled helicopter (Zou, Nonlinear Dynamics 2015): position loop (14)-(15), command attitude (21), attitude loop (25)-(29), allocation (38)" author="HeliFMU" version="0.1.0" generationTool="HeliFMU fmi2-layer" variableNamingConvention="structured" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="heli_controller" canGetAndSetFMUstate="true" canSerializeFMUstate="true" completedIntegratorStepNotNeeded="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="heli_controller" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true" maxOutputDerivativeOrder="1"/>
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
    <Unit name="m/s3">
      <BaseUnit m="1" s="-3"/>
    </Unit>
    <Unit name="m/s4">
      <BaseUnit m="1" s="-4"/>
    </Unit>
    <Unit name="N.m/s">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="1/m">
      <BaseUnit m="-1"/>
    </Unit>
    <Unit name="s/m">
      <BaseUnit m="-1" s="1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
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
    <Unit name="N.m.s">
      <BaseUnit kg="1" m="2" s="-1"/>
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
    <ScalarVariable name="l_p" valueReference="0" description="position-loop gain l_p of (14)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s/m" start="0.5"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="k_p" valueReference="1" description="position-loop gain k_p of (14)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/m" start="1.0"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="alpha_p" valueReference="2" description="position-loop gain alpha_p of (14)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="1.0"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="beta_p" valueReference="3" description="position-loop gain beta_p of (14)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="4.0"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="k_R" valueReference="4" description="attitude gain k_R of (27)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="8.0"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="k_omega" valueReference="5" description="angular-rate gain k_omega of (28)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s" start="8.0"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="gamma_f" valueReference="6" description="adaptation gain gamma_f of (15)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.02"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="gamma_tau1" valueReference="7" description="adaptation gain gamma_tau1 of (29)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.02"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="gamma_tau2" valueReference="8" description="leakage gain gamma_tau2 of (29)" causality="parameter" variability="fixed" initial="exact">
      <Real start="2.5"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="eps_f" valueReference="9" description="smoothing width epsilon_f of (14)-(15)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" start="0.02"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="eps_tau" valueReference="10" description="smoothing width epsilon_tau of (28)-(29)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.02"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="kappa_f_x" valueReference="11" description="bound kappa_f of sigma_hat_x in (15)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="2.0"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="kappa_f_y" valueReference="12" description="bound kappa_f of sigma_hat_y in (15)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="2.0"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="kappa_f_z" valueReference="13" description="bound kappa_f of sigma_hat_z in (15)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="2.0"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="filter_omega" valueReference="14" description="command-filter natural frequency" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="40.0"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="filter_zeta" valueReference="15" description="command-filter damping ratio" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.9"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="m" valueReference="20" description="nominal mass m used by (20)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" start="8.2"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="J_x" valueReference="21" description="nominal roll inertia J_x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="0.18"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="J_y" valueReference="22" description="nominal pitch inertia J_y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="0.34"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="J_z" valueReference="23" description="nominal yaw inertia J_z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="0.28"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="g" valueReference="24" description="gravitational acceleration g" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="9.81"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="h_m" valueReference="25" description="nominal main-rotor hub height above the c.g." causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.235"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="l_m" valueReference="26" description="nominal main-rotor hub offset ahead of the c.g." causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="h_t" valueReference="27" description="nominal tail-rotor height above the c.g." causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.08"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="l_t" valueReference="28" description="nominal tail-rotor arm behind the c.g." causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.91"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="L_b" valueReference="29" description="nominal hub stiffness, roll" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" start="54.0"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="M_a" valueReference="30" description="nominal hub stiffness, pitch" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" start="54.0"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="C_m" valueReference="31" description="nominal main-rotor torque coefficient of (7) [N^-0.5 m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.002785"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="D_m" valueReference="32" description="nominal main-rotor profile torque of (7)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" start="4.289"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="C_t" valueReference="33" description="nominal tail-rotor torque coefficient of (7) [N^-0.5 m]" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.003563"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="D_t" valueReference="34" description="nominal tail-rotor profile torque of (7)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" start="0.03687"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="p_hover_x" valueReference="40" description="hover point x for reference = 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="p_hover_y" valueReference="41" description="hover point y for reference = 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="p_hover_z" valueReference="42" description="hover point z for reference = 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="10.0"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="solver_step" valueReference="43" description="largest RK4 substep of the internal states" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.001"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="reference" valueReference="50" description="reference trajectory: 0 = external inputs p_ref/v_ref/a_ref, 1 = the paper&apos;s lift and figure-eight, 2 = hover at p_hover" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1" min="0" max="2"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="p_x" valueReference="100" description="measured position x, earth frame" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="p_y" valueReference="101" description="measured position y, earth frame" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="p_z" valueReference="102" description="measured position z (up), earth frame" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="v_x" valueReference="103" description="measured velocity x, earth frame" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="v_y" valueReference="104" description="measured velocity y, earth frame" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="v_z" valueReference="105" description="measured velocity z, earth frame" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="R_11" valueReference="106" description="measured rotation body to earth, row 1 column 1" causality="input" variability="continuous">
      <Real start="1.0"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="R_12" valueReference="107" description="measured rotation body to earth, row 1 column 2" causality="input" variability="continuous">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="R_13" valueReference="108" description="measured rotation body to earth, row 1 column 3" causality="input" variability="continuous">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- 46 -->
    <ScalarVariable name="R_21" valueReference="109" description="measured rotation body to earth, row 2 column 1" causality="input" variability="continuous">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="R_22" valueReference="110" description="measured rotation body to earth, row 2 column 2" causality="input" variability="continuous">
      <Real start="1.0"/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="R_23" valueReference="111" description="measured rotation body to earth, row 2 column 3" causality="input" variability="continuous">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="R_31" valueReference="112" description="measured rotation body to earth, row 3 column 1" causality="input" variability="continuous">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- 50 -->
    <ScalarVariable name="R_32" valueReference="113" description="measured rotation body to earth, row 3 column 2" causality="input" variability="continuous">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- 51 -->
    <ScalarVariable name="R_33" valueReference="114" description="measured rotation body to earth, row 3 column 3" causality="input" variability="continuous">
      <Real start="1.0"/>
    </ScalarVariable>
    <!-- 52 -->
    <ScalarVariable name="omega_x" valueReference="115" description="measured body angular velocity x" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 53 -->
    <ScalarVariable name="omega_y" valueReference="116" description="measured body angular velocity y" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 54 -->
    <ScalarVariable name="omega_z" valueReference="117" description="measured body angular velocity z" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 55 -->
    <ScalarVariable name="p_ref_x" valueReference="118" description="external reference position x (reference = 0)" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 56 -->
    <ScalarVariable name="p_ref_y" valueReference="119" description="external reference position y (reference = 0)" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 57 -->
    <ScalarVariable name="p_ref_z" valueReference="120" description="external reference position z (reference = 0)" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 58 -->
    <ScalarVariable name="v_ref_x" valueReference="121" description="external reference velocity x (reference = 0)" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 59 -->
    <ScalarVariable name="v_ref_y" valueReference="122" description="external reference velocity y (reference = 0)" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 60 -->
    <ScalarVariable name="v_ref_z" valueReference="123" description="external reference velocity z (reference = 0)" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 61 -->
    <ScalarVariable name="a_ref_x" valueReference="124" description="external reference acceleration x (reference = 0)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- 62 -->
    <ScalarVariable name="a_ref_y" valueReference="125" description="external reference acceleration y (reference = 0)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- 63 -->
    <ScalarVariable name="a_ref_z" valueReference="126" description="external reference acceleration z (reference = 0)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- 64 -->
    <ScalarVariable name="T_m" valueReference="200" description="main-rotor thrust command T_m = m ||U|| (20)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 65 -->
    <ScalarVariable name="T_t" valueReference="201" description="tail-rotor thrust command from the allocation (38)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 66 -->
    <ScalarVariable name="a_s" valueReference="202" description="longitudinal flapping command from the allocation (38)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 67 -->
    <ScalarVariable name="b_s" valueReference="203" description="lateral flapping command from the allocation (38)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 68 -->
    <ScalarVariable name="p_c_x" valueReference="204" description="reference position in use x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 69 -->
    <ScalarVariable name="p_c_y" valueReference="205" description="reference position in use y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 70 -->
    <ScalarVariable name="p_c_z" valueReference="206" description="reference position in use z" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 71 -->
    <ScalarVariable name="p_e_x" valueReference="207" description="position error p - p_c x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 72 -->
    <ScalarVariable name="p_e_y" valueReference="208" description="position error p - p_c y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 73 -->
    <ScalarVariable name="p_e_z" valueReference="209" description="position error p - p_c z" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 74 -->
    <ScalarVariable name="e_R_x" valueReference="210" description="attitude error e_R of (25), x" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 75 -->
    <ScalarVariable name="e_R_y" valueReference="211" description="attitude error e_R of (25), y" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 76 -->
    <ScalarVariable name="e_R_z" valueReference="212" description="attitude error e_R of (25), z" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 77 -->
    <ScalarVariable name="e_R_norm" valueReference="213" description="||e_R||, below 1 when no singularity" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 78 -->
    <ScalarVariable name="sigma_hat_x" valueReference="214" description="adaptive bound estimate sigma_hat of (15), x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 79 -->
    <ScalarVariable name="sigma_hat_y" valueReference="215" description="adaptive bound estimate sigma_hat of (15), y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 80 -->
    <ScalarVariable name="sigma_hat_z" valueReference="216" description="adaptive bound estimate sigma_hat of (15), z" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 81 -->
    <ScalarVariable name="zeta_hat_x" valueReference="217" description="adaptive bound estimate varsigma_hat of (29), x" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 82 -->
    <ScalarVariable name="zeta_hat_y" valueReference="218" description="adaptive bound estimate varsigma_hat of (29), y" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 83 -->
    <ScalarVariable name="zeta_hat_z" valueReference="219" description="adaptive bound estimate varsigma_hat of (29), z" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 84 -->
    <ScalarVariable name="U_x" valueReference="220" description="position-loop control U of (14), x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 85 -->
    <ScalarVariable name="U_y" valueReference="221" description="position-loop control U of (14), y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 86 -->
    <ScalarVariable name="U_z" valueReference="222" description="position-loop control U of (14), z" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 87 -->
    <ScalarVariable name="filter_x1_x" valueReference="230" description="command filter state x1 (filtered U), x" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 88 -->
    <ScalarVariable name="filter_x1_y" valueReference="231" description="command filter state x1 (filtered U), y" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 89 -->
    <ScalarVariable name="filter_x1_z" valueReference="232" description="command filter state x1 (filtered U), z" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 90 -->
    <ScalarVariable name="filter_x2_x" valueReference="233" description="command filter state x2 (filtered dU/dt), x" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s3"/>
    </ScalarVariable>
    <!-- 91 -->
    <ScalarVariable name="filter_x2_y" valueReference="234" description="command filter state x2 (filtered dU/dt), y" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s3"/>
    </ScalarVariable>
    <!-- 92 -->
    <ScalarVariable name="filter_x2_z" valueReference="235" description="command filter state x2 (filtered dU/dt), z" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s3"/>
    </ScalarVariable>
    <!-- 93 -->
    <ScalarVariable name="der(sigma_hat_x)" valueReference="300" description="derivative of sigma_hat_x" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s3" derivative="78"/>
    </ScalarVariable>
    <!-- 94 -->
    <ScalarVariable name="der(sigma_hat_y)" valueReference="301" description="derivative of sigma_hat_y" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s3" derivative="79"/>
    </ScalarVariable>
    <!-- 95 -->
    <ScalarVariable name="der(sigma_hat_z)" valueReference="302" description="derivative of sigma_hat_z" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s3" derivative="80"/>
    </ScalarVariable>
    <!-- 96 -->
    <ScalarVariable name="der(zeta_hat_x)" valueReference="303" description="derivative of zeta_hat_x" causality="local" variability="continuous" initial="calculated">
      <Real unit="N.m/s" derivative="81"/>
    </ScalarVariable>
    <!-- 97 -->
    <ScalarVariable name="der(zeta_hat_y)" valueReference="304" description="derivative of zeta_hat_y" causality="local" variability="continuous" initial="calculated">
      <Real unit="N.m/s" derivative="82"/>
    </ScalarVariable>
    <!-- 98 -->
    <ScalarVariable name="der(zeta_hat_z)" valueReference="305" description="derivative of zeta_hat_z" causality="local" variability="continuous" initial="calculated">
      <Real unit="N.m/s" derivative="83"/>
    </ScalarVariable>
    <!-- 99 -->
    <ScalarVariable name="der(filter_x1_x)" valueReference="306" description="derivative of filter_x1_x" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s3" derivative="87"/>
    </ScalarVariable>
    <!-- 100 -->
    <ScalarVariable name="der(filter_x1_y)" valueReference="307" description="derivative of filter_x1_y" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s3" derivative="88"/>
    </ScalarVariable>
    <!-- 101 -->
    <ScalarVariable name="der(filter_x1_z)" valueReference="308" description="derivative of filter_x1_z" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s3" derivative="89"/>
    </ScalarVariable>
    <!-- 102 -->
    <ScalarVariable name="der(filter_x2_x)" valueReference="309" description="derivative of filter_x2_x" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s4" derivative="90"/>
    </ScalarVariable>
    <!-- 103 -->
    <ScalarVariable name="der(filter_x2_y)" valueReference="310" description="derivative of filter_x2_y" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s4" derivative="91"/>
    </ScalarVariable>
    <!-- 104 -->
    <ScalarVariable name="der(filter_x2_z)" valueReference="311" description="derivative of filter_x2_z" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s4" derivative="92"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="64" dependencies="37 38 39 40 41 42 55 56 57 58 59 60 61 62 63 78 79 80"/>
      <Unknown index="65" dependencies="37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 78 79 80 81 82 83 87 88 89 90 91 92"/>
      <Unknown index="66" dependencies="37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 78 79 80 81 82 83 87 88 89 90 91 92"/>
      <Unknown index="67" dependencies="37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 78 79 80 81 82 83 87 88 89 90 91 92"/>
      <Unknown index="68" dependencies="55" dependenciesKind="fixed"/>
      <Unknown index="69" dependencies="56" dependenciesKind="fixed"/>
      <Unknown index="70" dependencies="57" dependenciesKind="fixed"/>
      <Unknown index="71" dependencies="37 55" dependenciesKind="constant fixed"/>
      <Unknown index="72" dependencies="38 56" dependenciesKind="constant fixed"/>
      <Unknown index="73" dependencies="39 57" dependenciesKind="constant fixed"/>
      <Unknown index="74" dependencies="43 44 45 46 47 48 49 50 51 87 88 89"/>
      <Unknown index="75" dependencies="43 44 45 46 47 48 49 50 51 87 88 89"/>
      <Unknown index="76" dependencies="43 44 45 46 47 48 49 50 51 87 88 89"/>
      <Unknown index="77" dependencies="43 44 45 46 47 48 49 50 51 87 88 89"/>
      <Unknown index="78" dependencies="78" dependenciesKind="constant"/>
      <Unknown index="79" dependencies="79" dependenciesKind="constant"/>
      <Unknown index="80" dependencies="80" dependenciesKind="constant"/>
      <Unknown index="81" dependencies="81" dependenciesKind="constant"/>
      <Unknown index="82" dependencies="82" dependenciesKind="constant"/>
      <Unknown index="83" dependencies="83" dependenciesKind="constant"/>
      <Unknown index="84" dependencies="37 40 55 58 61 78" dependenciesKind="dependent dependent dependent dependent fixed dependent"/>
      <Unknown index="85" dependencies="38 41 56 59 62 79" dependenciesKind="dependent dependent dependent dependent fixed dependent"/>
      <Unknown index="86" dependencies="39 42 57 60 63 80" dependenciesKind="dependent dependent dependent dependent fixed dependent"/>
    </Outputs>
    <Derivatives>
      <Unknown index="93" dependencies="37 40 55 58 78"/>
      <Unknown index="94" dependencies="38 41 56 59 79"/>
      <Unknown index="95" dependencies="39 42 57 60 80"/>
      <Unknown index="96" dependencies="43 44 45 46 47 48 49 50 51 52 81 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent fixed dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="97" dependencies="43 44 45 46 47 48 49 50 51 53 82 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent fixed dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="98" dependencies="43 44 45 46 47 48 49 50 51 54 83 87 88 89 90 91 92" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent fixed dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="99" dependencies="90" dependenciesKind="constant"/>
      <Unknown index="100" dependencies="91" dependenciesKind="constant"/>
      <Unknown index="101" dependencies="92" dependenciesKind="constant"/>
      <Unknown index="102" dependencies="37 40 55 58 61 78 87 90" dependenciesKind="dependent dependent dependent dependent fixed dependent fixed fixed"/>
      <Unknown index="103" dependencies="38 41 56 59 62 79 88 91" dependenciesKind="dependent dependent dependent dependent fixed dependent fixed fixed"/>
      <Unknown index="104" dependencies="39 42 57 60 63 80 89 92" dependenciesKind="dependent dependent dependent dependent fixed dependent fixed fixed"/>
    </Derivatives>
    <InitialUnknowns>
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
      <Unknown index="78" dependencies=""/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="80" dependencies=""/>
      <Unknown index="81" dependencies=""/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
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
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
