use super::{PipelineSequence, RateController, RecoveryNode, RoundRobin};
use crate::{Port, Registry};

/// Registers Nav2's `PipelineSequence`, `RecoveryNode`, `RoundRobin` and
/// `RateController` under their Nav2 names.
///
/// ```
/// use bt_core::{nav2, Registry, Status};
/// let mut registry = Registry::<()>::new();
/// nav2::register(&mut registry);
/// registry.register_action_fn("FollowPath", |_: &mut ()| Status::Running)
///     .register_action_fn("ClearCostmap", |_: &mut ()| Status::Success);
/// let tree = registry.load_tree(r#"<root BTCPP_format="4"><BehaviorTree ID="Nav">
///   <RecoveryNode number_of_retries="6"><FollowPath/><ClearCostmap/></RecoveryNode>
/// </BehaviorTree></root>"#)?;
/// # Ok::<(), bt_core::Error>(())
/// ```
pub fn register<C: 'static>(registry: &mut Registry<C>) -> &mut Registry<C> {
    registry
        .register_control("PipelineSequence", &[], |_| {
            Ok(Box::<PipelineSequence>::default())
        })
        .register_control("RoundRobin", &[], |_| Ok(Box::<RoundRobin>::default()))
        .register_control(
            "RecoveryNode",
            &[Port::input::<u32>("number_of_retries")
                .with_default(1)
                .describe("how many times the first child is retried after a recovery")],
            |ports| {
                Ok(Box::new(RecoveryNode::new(
                    ports.require("number_of_retries")?,
                )))
            },
        )
        .register_control(
            "RateController",
            &[Port::input::<f64>("hz")
                .with_default(10)
                .describe("the rate at which the child is ticked (Hz)")],
            |ports| {
                let hz: f64 = ports.require("hz")?;
                if !(hz.is_finite() && hz > 0.0) {
                    return Err(ports.error("hz", "must be a positive rate"));
                }
                Ok(Box::new(RateController::new(hz)))
            },
        )
}
