<?xml version="1.0" encoding="UTF-8"?>
<!--
  push-coordinator's RecoveringTask (push-coordinator/trees/pushing.xml) with one more
  recovery branch: when the retries and the escape push have all failed, wait two
  seconds of task time for the box to settle and plan once more before the task fails.
  The scenario examples/scenarios/patient.json runs it in the corridor (see README).
-->
<root BTCPP_format="4" main_tree_to_execute="PatientTask">
  <BehaviorTree ID="PatientTask">
    <ReactiveFallback name="ManipulationTask">
      <ObjectAtTarget name="ObjectAtTarget?"/>
      <ReactiveSequence name="Manipulate">
        <ReactiveFallback name="PlanIsFeasible">
          <ReferenceFeasible name="ReferenceFeasible?"/>
          <Fallback name="RecoverPlan">
            <RetryUntilSuccessful name="RetryPlan" num_attempts="3">
              <ComputePlan name="ComputePlan!"/>
            </RetryUntilSuccessful>
            <EscapePush name="EscapePush!"/>
            <Sequence name="WaitAndReplan">
              <Sleep name="Settle" msec="2000"/>
              <ComputePlan name="ComputePlan!"/>
            </Sequence>
          </Fallback>
        </ReactiveFallback>
        <ReactiveFallback name="RobotInContact">
          <ProperContact name="ProperContact?"/>
          <Sequence name="RepositionRobot">
            <ReactiveFallback name="RobotIsFree">
              <FarFromObject name="FarFromObject?"/>
              <MoveAway name="MoveAway!"/>
            </ReactiveFallback>
            <AlignWithSide name="AlignWithSide!"/>
            <MoveInContact name="MoveInContact!"/>
          </Sequence>
        </ReactiveFallback>
        <PushAlongTrajectory name="PushAlongTrajectory!"/>
      </ReactiveSequence>
    </ReactiveFallback>
  </BehaviorTree>
</root>
