<?xml version="1.0" encoding="UTF-8"?>
<policy version="0.2.0">
  <enclaves>
    <enclave path="/orient_cell/orient_planner">
      <profiles>
        <profile ns="/" node="orient_planner">
          <topics publish="ALLOW">
            <topic>/orient_planner/last_plan</topic>
            <topic>/orient_planner/part_outline</topic>
            <topic>/orient_planner/plan/_service_event</topic>
            <topic>/orient_planner/settings</topic>
            <topic>/parameter_events</topic>
            <topic>/ros_discovery_info</topic>
            <topic>/rosout</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/ros_discovery_info</topic>
          </topics>
          <services reply="ALLOW">
            <service>/orient_planner/describe_parameters</service>
            <service>/orient_planner/get_parameter_types</service>
            <service>/orient_planner/get_parameters</service>
            <service>/orient_planner/get_type_description</service>
            <service>/orient_planner/list_parameters</service>
            <service>/orient_planner/plan</service>
            <service>/orient_planner/set_parameters</service>
            <service>/orient_planner/set_parameters_atomically</service>
          </services>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/orient_cell/gripper_executor">
      <profiles>
        <profile ns="/" node="gripper_executor">
          <topics publish="ALLOW">
            <topic>/gripper/command</topic>
            <topic>/gripper/jaw_angle_cmd</topic>
            <topic>/gripper_executor/execute/_service_event</topic>
            <topic>/gripper_executor/settings</topic>
            <topic>/gripper_executor/status</topic>
            <topic>/gripper_executor/transition_event</topic>
            <topic>/parameter_events</topic>
            <topic>/ros_discovery_info</topic>
            <topic>/rosout</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/gripper/state</topic>
            <topic>/ros_discovery_info</topic>
          </topics>
          <services reply="ALLOW">
            <service>/gripper_executor/cancel</service>
            <service>/gripper_executor/change_state</service>
            <service>/gripper_executor/describe_parameters</service>
            <service>/gripper_executor/execute</service>
            <service>/gripper_executor/get_available_states</service>
            <service>/gripper_executor/get_available_transitions</service>
            <service>/gripper_executor/get_parameter_types</service>
            <service>/gripper_executor/get_parameters</service>
            <service>/gripper_executor/get_state</service>
            <service>/gripper_executor/get_transition_graph</service>
            <service>/gripper_executor/get_type_description</service>
            <service>/gripper_executor/list_parameters</service>
            <service>/gripper_executor/set_parameters</service>
            <service>/gripper_executor/set_parameters_atomically</service>
          </services>
          <services request="ALLOW">
            <service>/orient_planner/plan</service>
          </services>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/orient_cell/feeder_sim">
      <profiles>
        <profile ns="/" node="feeder_sim">
          <topics publish="ALLOW">
            <topic>/cell/markers</topic>
            <topic>/feeder_sim/reset/_service_event</topic>
            <topic>/feeder_sim/settings</topic>
            <topic>/feeder_sim/transition_event</topic>
            <topic>/gripper/joint_states</topic>
            <topic>/gripper/state</topic>
            <topic>/parameter_events</topic>
            <topic>/part/pose</topic>
            <topic>/ros_discovery_info</topic>
            <topic>/rosout</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/gripper/command</topic>
            <topic>/gripper/jaw_angle_cmd</topic>
            <topic>/ros_discovery_info</topic>
          </topics>
          <services reply="ALLOW">
            <service>/feeder_sim/change_state</service>
            <service>/feeder_sim/describe_parameters</service>
            <service>/feeder_sim/get_available_states</service>
            <service>/feeder_sim/get_available_transitions</service>
            <service>/feeder_sim/get_parameter_types</service>
            <service>/feeder_sim/get_parameters</service>
            <service>/feeder_sim/get_state</service>
            <service>/feeder_sim/get_transition_graph</service>
            <service>/feeder_sim/get_type_description</service>
            <service>/feeder_sim/list_parameters</service>
            <service>/feeder_sim/reset</service>
            <service>/feeder_sim/set_parameters</service>
            <service>/feeder_sim/set_parameters_atomically</service>
          </services>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/orient_cell/cell_recorder">
      <profiles>
        <profile ns="/" node="cell_recorder">
          <topics publish="ALLOW">
            <topic>/cell_recorder/settings</topic>
            <topic>/parameter_events</topic>
            <topic>/ros_discovery_info</topic>
            <topic>/rosout</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/*</topic>
            <topic>/ros_discovery_info</topic>
          </topics>
          <services reply="ALLOW">
            <service>/cell_recorder/describe_parameters</service>
            <service>/cell_recorder/get_parameter_types</service>
            <service>/cell_recorder/get_parameters</service>
            <service>/cell_recorder/get_type_description</service>
            <service>/cell_recorder/list_parameters</service>
            <service>/cell_recorder/set_parameters</service>
            <service>/cell_recorder/set_parameters_atomically</service>
          </services>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/orient_cell/cell_live_view">
      <profiles>
        <profile ns="/" node="cell_live_view">
          <topics publish="ALLOW">
            <topic>/cell_live_view/settings</topic>
            <topic>/parameter_events</topic>
            <topic>/ros_discovery_info</topic>
            <topic>/rosout</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/cell/markers</topic>
            <topic>/gripper/jaw_angle_cmd</topic>
            <topic>/gripper/joint_states</topic>
            <topic>/gripper/state</topic>
            <topic>/gripper_executor/status</topic>
            <topic>/orient_planner/last_plan</topic>
            <topic>/part/pose</topic>
            <topic>/ros_discovery_info</topic>
            <topic>/rosout</topic>
          </topics>
          <services reply="ALLOW">
            <service>/cell_live_view/describe_parameters</service>
            <service>/cell_live_view/get_parameter_types</service>
            <service>/cell_live_view/get_parameters</service>
            <service>/cell_live_view/get_type_description</service>
            <service>/cell_live_view/list_parameters</service>
            <service>/cell_live_view/set_parameters</service>
            <service>/cell_live_view/set_parameters_atomically</service>
          </services>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/orient_cell/controller">
      <profiles>
        <profile ns="/" node="orient_cell_client">
          <topics publish="ALLOW">
            <topic>/parameter_events</topic>
            <topic>/ros_discovery_info</topic>
            <topic>/rosout</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/gripper_executor/status</topic>
            <topic>/orient_planner/last_plan</topic>
            <topic>/part/pose</topic>
            <topic>/ros_discovery_info</topic>
          </topics>
          <services reply="ALLOW">
            <service>/orient_cell_client/describe_parameters</service>
            <service>/orient_cell_client/get_parameter_types</service>
            <service>/orient_cell_client/get_parameters</service>
            <service>/orient_cell_client/get_type_description</service>
            <service>/orient_cell_client/list_parameters</service>
            <service>/orient_cell_client/set_parameters</service>
            <service>/orient_cell_client/set_parameters_atomically</service>
          </services>
          <services request="ALLOW">
            <service>/cell_live_view/get_parameters</service>
            <service>/cell_recorder/get_parameters</service>
            <service>/feeder_sim/change_state</service>
            <service>/feeder_sim/get_available_states</service>
            <service>/feeder_sim/get_available_transitions</service>
            <service>/feeder_sim/get_parameters</service>
            <service>/feeder_sim/get_state</service>
            <service>/feeder_sim/get_transition_graph</service>
            <service>/feeder_sim/reset</service>
            <service>/gripper_executor/cancel</service>
            <service>/gripper_executor/change_state</service>
            <service>/gripper_executor/execute</service>
            <service>/gripper_executor/get_available_states</service>
            <service>/gripper_executor/get_available_transitions</service>
            <service>/gripper_executor/get_parameters</service>
            <service>/gripper_executor/get_state</service>
            <service>/gripper_executor/get_transition_graph</service>
            <service>/orient_planner/get_parameters</service>
            <service>/orient_planner/plan</service>
          </services>
        </profile>
      </profiles>
    </enclave>
    <enclave path="/orient_cell/replay">
      <profiles>
        <profile ns="/" node="orient_replay">
          <topics publish="ALLOW">
            <topic>/cell/markers</topic>
            <topic>/gripper/command</topic>
            <topic>/gripper/jaw_angle_cmd</topic>
            <topic>/gripper/joint_states</topic>
            <topic>/gripper/state</topic>
            <topic>/gripper_executor/status</topic>
            <topic>/orient_planner/last_plan</topic>
            <topic>/orient_planner/part_outline</topic>
            <topic>/parameter_events</topic>
            <topic>/part/pose</topic>
            <topic>/ros_discovery_info</topic>
            <topic>/rosout</topic>
          </topics>
          <topics subscribe="ALLOW">
            <topic>/ros_discovery_info</topic>
          </topics>
          <services reply="ALLOW">
            <service>/orient_replay/describe_parameters</service>
            <service>/orient_replay/get_parameter_types</service>
            <service>/orient_replay/get_parameters</service>
            <service>/orient_replay/get_type_description</service>
            <service>/orient_replay/list_parameters</service>
            <service>/orient_replay/set_parameters</service>
            <service>/orient_replay/set_parameters_atomically</service>
          </services>
          <services request="ALLOW">
            <service>/orient_planner/plan</service>
          </services>
        </profile>
      </profiles>
    </enclave>
  </enclaves>
</policy>
