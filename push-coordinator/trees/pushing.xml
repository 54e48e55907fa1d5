<?xml version="1.0" encoding="UTF-8"?>
<!--
  The pushing task's behavior trees (BehaviorTree.CPP v4), loaded by push-coordinator
  through bt-core's Registry with the coordinator's conditions and actions.

  PaperTask is the paper's Fig. 6 exactly: any failure ends the task.
  RecoveringTask (the default) puts a recovery in place of the paper's lone ComputePlan!,
  in the manner of Nav2's RecoveryNode: planning is retried, each attempt from the
  object's pose of that moment, then a plan that starts with an escape push is sought;
  only then does the task fail.

  The plan flows through the blackboard entry {plan}: ComputePlan! and EscapePush! write it,
  the conditions judge it while it is the plan under way, the repositioning moves and the
  push take it up when they start.

  To change the behaviour, copy this file, edit it (in a text editor or in Groot2) and
  name it in the coordinator's settings (`tree_file`).
-->
<root BTCPP_format="4" main_tree_to_execute="RecoveringTask">
  <BehaviorTree ID="PaperTask">
    <ReactiveFallback name="ManipulationTask">
      <ObjectAtTarget name="ObjectAtTarget?"/>
      <ReactiveSequence name="Manipulate">
        <ReactiveFallback name="PlanIsFeasible">
          <ReferenceFeasible name="ReferenceFeasible?" plan="{plan}"/>
          <ComputePlan name="ComputePlan!" plan="{plan}"/>
        </ReactiveFallback>
        <ReactiveFallback name="RobotInContact">
          <ProperContact name="ProperContact?" plan="{plan}"/>
          <Sequence name="RepositionRobot">
            <ReactiveFallback name="RobotIsFree">
              <FarFromObject name="FarFromObject?"/>
              <MoveAway name="MoveAway!"/>
            </ReactiveFallback>
            <AlignWithSide name="AlignWithSide!" plan="{plan}"/>
            <MoveInContact name="MoveInContact!" plan="{plan}"/>
          </Sequence>
        </ReactiveFallback>
        <PushAlongTrajectory name="PushAlongTrajectory!" plan="{plan}"/>
      </ReactiveSequence>
    </ReactiveFallback>
  </BehaviorTree>
  <BehaviorTree ID="RecoveringTask">
    <ReactiveFallback name="ManipulationTask">
      <ObjectAtTarget name="ObjectAtTarget?"/>
      <ReactiveSequence name="Manipulate">
        <ReactiveFallback name="PlanIsFeasible">
          <ReferenceFeasible name="ReferenceFeasible?" plan="{plan}"/>
          <Fallback name="RecoverPlan">
            <RetryUntilSuccessful name="RetryPlan" num_attempts="3">
              <ComputePlan name="ComputePlan!" plan="{plan}"/>
            </RetryUntilSuccessful>
            <EscapePush name="EscapePush!" plan="{plan}"/>
          </Fallback>
        </ReactiveFallback>
        <ReactiveFallback name="RobotInContact">
          <ProperContact name="ProperContact?" plan="{plan}"/>
          <Sequence name="RepositionRobot">
            <ReactiveFallback name="RobotIsFree">
              <FarFromObject name="FarFromObject?"/>
              <MoveAway name="MoveAway!"/>
            </ReactiveFallback>
            <AlignWithSide name="AlignWithSide!" plan="{plan}"/>
            <MoveInContact name="MoveInContact!" plan="{plan}"/>
          </Sequence>
        </ReactiveFallback>
        <PushAlongTrajectory name="PushAlongTrajectory!" plan="{plan}"/>
      </ReactiveSequence>
    </ReactiveFallback>
  </BehaviorTree>
</root>
