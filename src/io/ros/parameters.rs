//! The node's parameters: `use_sim_time` and the environment's fields by dotted name.
//! The services answer reads from a table the loop keeps up to date and hand every set
//! to the loop, which applies it to the world, re-reads the table and announces what
//! changed on /parameter_events (a set, a reset, a timeline event: every change passes
//! through the loop).

use std::sync::{Arc, Mutex};

use ros2_client::parameters::raw;
use ros2_client::{
    rcl_interfaces as rcl, Context, Node, ParameterValue, Publisher, ServiceMapping,
    ServiceTypeName,
};

use super::host::WorldHost;
use super::services::{serve_by_loop, service_qos, Control, Waker};
use super::topics::{topic_name, Names};

/// What the read-only parameter services answer from.
pub type ParamTable = Arc<Mutex<Vec<(String, ParameterValue)>>>;

/// The loop's side of the parameters: `use_sim_time`, the table, and the world's
/// parameter generation when the table was last re-read.
pub struct Parameters {
    pub table: ParamTable,
    pub use_sim_time: bool,
    generation: u64,
    /// The node's fully qualified name, for /parameter_events.
    node: String,
}

impl Parameters {
    pub fn new(table: ParamTable, node: String) -> Self {
        Self {
            table,
            use_sim_time: false,
            generation: 0,
            node,
        }
    }

    /// Whether the world changed its parameters since the last re-read (a timeline event).
    pub fn stale(&self, host: &dyn WorldHost) -> bool {
        host.parameters_generation() != self.generation
    }

    /// Each of `list` set on its own; `use_sim_time` here, the rest on the world.
    pub fn set_each(
        &mut self,
        host: &mut dyn WorldHost,
        list: &[(String, ParameterValue)],
    ) -> Vec<Result<(), String>> {
        list.iter()
            .map(|(name, value)| {
                if name == "use_sim_time" {
                    match value {
                        ParameterValue::Boolean(b) => {
                            self.use_sim_time = *b;
                            Ok(())
                        }
                        _ => Err("use_sim_time must be a bool".into()),
                    }
                } else {
                    host.set_parameter(name, value)
                }
            })
            .collect()
    }

    /// `use_sim_time` and environment fields together: all of them, or none (then the
    /// reason).
    pub fn set_atomically(
        &mut self,
        host: &mut dyn WorldHost,
        list: &[(String, ParameterValue)],
    ) -> Result<(), String> {
        let mut use_sim_time = None;
        let mut environment = Vec::with_capacity(list.len());
        for (name, value) in list {
            match (name.as_str(), value) {
                ("use_sim_time", ParameterValue::Boolean(b)) => use_sim_time = Some(*b),
                ("use_sim_time", _) => return Err("use_sim_time must be a bool".into()),
                _ => environment.push((name.clone(), value.clone())),
            }
        }
        if !environment.is_empty() {
            host.set_parameters(&environment)?;
        }
        if let Some(b) = use_sim_time {
            self.use_sim_time = b;
        }
        Ok(())
    }

    /// Re-read the parameters into the table the services answer from and, if `announce`,
    /// return the /parameter_events message of what differs (new, changed, deleted),
    /// stamped `now_ns` (the simulation clock); None if nothing does.
    pub fn sync(
        &mut self,
        host: &dyn WorldHost,
        now_ns: i64,
        announce: bool,
    ) -> Option<raw::ParameterEvent> {
        self.generation = host.parameters_generation();
        let mut now = vec![(
            "use_sim_time".to_string(),
            ParameterValue::Boolean(self.use_sim_time),
        )];
        now.extend(host.parameters());
        let before = std::mem::replace(&mut *self.table.lock().unwrap(), now.clone());
        if !announce {
            return None;
        }
        let find = |table: &[(String, ParameterValue)], name: &str| {
            table
                .iter()
                .find(|(n, _)| n == name)
                .map(|(_, v)| v.clone())
        };
        let msg = |(n, v): &(String, ParameterValue)| raw::Parameter {
            name: n.clone(),
            value: v.clone().into(),
        };
        let new_parameters: Vec<_> = now
            .iter()
            .filter(|(n, _)| find(&before, n).is_none())
            .map(msg)
            .collect();
        let changed_parameters: Vec<_> = now
            .iter()
            .filter(|(n, v)| find(&before, n).is_some_and(|b| b != *v))
            .map(msg)
            .collect();
        let deleted_parameters: Vec<_> = before
            .iter()
            .filter(|(n, _)| find(&now, n).is_none())
            .map(msg)
            .collect();
        if new_parameters.is_empty()
            && changed_parameters.is_empty()
            && deleted_parameters.is_empty()
        {
            return None;
        }
        Some(raw::ParameterEvent {
            stamp: ros2_client::builtin_interfaces::Time::from_nanos(now_ns),
            node: self.node.clone(),
            new_parameters,
            changed_parameters,
            deleted_parameters,
        })
    }
}

/// The parameter services in the node's private namespace, in the node's service framing,
/// and the /parameter_events publisher (the loop announces every change through it).
pub fn spawn_parameter_services(
    node: &mut Node,
    runtime: &tokio::runtime::Runtime,
    names: &Names,
    mapping: ServiceMapping,
    table: ParamTable,
    waker: Waker,
    ctx: &Context,
) -> Result<Publisher<raw::ParameterEvent>, String> {
    let qos = &service_qos();
    let ty = |n: &str| ServiceTypeName::new("rcl_interfaces", n);
    macro_rules! srv {
        ($req:ty, $resp:ty, $name:literal, $tn:literal) => {
            node.create_server::<$req, $resp>(
                mapping,
                &topic_name(&names.resolve(concat!("~/", $name)))?,
                &ty($tn),
                qos.clone(),
                qos.clone(),
            )
            .map_err(|e| format!("service ~/{}: {e:?}", $name))?
        };
    }
    let events: Publisher<raw::ParameterEvent> = node
        .create_publisher(&ctx.get_parameter_events_topic(), None)
        .map_err(|e| format!("/parameter_events: {e:?}"))?;

    // The four read-only services answer from the parameter table.
    serve_from_table(
        runtime,
        srv!(
            rcl::GetParametersRequest,
            rcl::GetParametersResponse,
            "get_parameters",
            "GetParameters"
        ),
        table.clone(),
        |req, g| rcl::GetParametersResponse {
            values: req
                .names
                .iter()
                .map(|n| {
                    g.iter()
                        .find(|(k, _)| k == n)
                        .map(|(_, v)| v.clone())
                        .unwrap_or(ParameterValue::NotSet)
                })
                .map(raw::ParameterValue::from)
                .collect(),
        },
    );
    serve_from_table(
        runtime,
        srv!(
            rcl::GetParameterTypesRequest,
            rcl::GetParameterTypesResponse,
            "get_parameter_types",
            "GetParameterTypes"
        ),
        table.clone(),
        |req, g| rcl::GetParameterTypesResponse {
            values: req
                .names
                .iter()
                .map(|n| {
                    g.iter()
                        .find(|(k, _)| k == n)
                        .map(|(_, v)| ParameterValue::to_parameter_type_raw(v))
                        .unwrap_or(0)
                })
                .collect(),
        },
    );
    serve_from_table(
        runtime,
        srv!(
            rcl::ListParametersRequest,
            rcl::ListParametersResponse,
            "list_parameters",
            "ListParameters"
        ),
        table.clone(),
        |req, g| {
            let names: Vec<String> = g
                .iter()
                .map(|(k, _)| k.clone())
                .filter(|k| {
                    req.prefixes.is_empty()
                        || req
                            .prefixes
                            .iter()
                            .any(|p| k == p || k.starts_with(&format!("{p}.")))
                })
                .collect();
            let mut prefixes: Vec<String> = names
                .iter()
                .filter_map(|k| k.rsplit_once('.').map(|(p, _)| p.to_string()))
                .collect();
            prefixes.dedup();
            rcl::ListParametersResponse {
                result: rcl::ListParametersResult { names, prefixes },
            }
        },
    );
    serve_from_table(
        runtime,
        srv!(
            rcl::DescribeParametersRequest,
            rcl::DescribeParametersResponse,
            "describe_parameters",
            "DescribeParameters"
        ),
        table,
        |req, g| {
            rcl::DescribeParametersResponse {
            values: req
                .names
                .iter()
                .map(|n| match g.iter().find(|(k, _)| k == n) {
                    Some((k, v)) => {
                        let mut d = ros2_client::parameters::ParameterDescriptor::from_value(k, v);
                        d.description = if k == "use_sim_time" {
                            "ROS convention; this node is the clock and always stamps from simulation time".into()
                        } else {
                            "scenario environment field; validated like the scenario file".into()
                        };
                        d.dynamic_typing = v.to_parameter_type() == ros2_client::parameters::ParameterType::Double;
                        raw::ParameterDescriptor::from(d)
                    }
                    None => raw::ParameterDescriptor::from(
                        ros2_client::parameters::ParameterDescriptor::unknown(n),
                    ),
                })
                .collect(),
        }
        },
    );
    let list_of = |req: rcl::SetParametersRequest| -> Vec<(String, ParameterValue)> {
        req.parameter
            .into_iter()
            .map(|p| (p.name, ParameterValue::from(p.value)))
            .collect()
    };
    serve_by_loop(
        runtime,
        srv!(
            rcl::SetParametersRequest,
            rcl::SetParametersResponse,
            "set_parameters",
            "SetParameters"
        ),
        waker.clone(),
        move |req, reply| {
            let list = list_of(req);
            let stopped = vec![Err("simulation stopped".into()); list.len()];
            (Control::SetParams(list, reply), stopped)
        },
        |results: Vec<Result<(), String>>| rcl::SetParametersResponse {
            results: results.into_iter().map(set_result).collect(),
        },
    );
    serve_by_loop(
        runtime,
        srv!(
            rcl::SetParametersRequest,
            rcl::SetParametersAtomicallyResponse,
            "set_parameters_atomically",
            "SetParametersAtomically"
        ),
        waker,
        move |req, reply| {
            let list = list_of(req);
            (
                Control::SetParamsAtomically(list, reply),
                Err("simulation stopped".into()),
            )
        },
        |r| rcl::SetParametersAtomicallyResponse {
            result: set_result(r),
        },
    );
    Ok(events)
}

/// A set's outcome as rcl_interfaces reports it.
fn set_result(r: Result<(), String>) -> raw::SetParametersResult {
    raw::SetParametersResult {
        successful: r.is_ok(),
        reason: r.err().unwrap_or_default(),
    }
}

/// Serve `server` until the runtime stops, answering each request from the parameter
/// table (locked only while `answer` runs, never across an await).
fn serve_from_table<Req, Resp>(
    runtime: &tokio::runtime::Runtime,
    server: ros2_client::Server<Req, Resp>,
    table: ParamTable,
    answer: impl Fn(&Req, &[(String, ParameterValue)]) -> Resp + Send + 'static,
) where
    Req: ros2_client::message::Message + Clone + Send + Sync + 'static,
    Resp: ros2_client::message::Message + Send + Sync + 'static,
{
    runtime.spawn(async move {
        loop {
            let Ok((id, req)) = server.async_receive_request().await else {
                continue;
            };
            let response = answer(&req, &table.lock().unwrap());
            let _ = server.async_send_response(id, response).await;
        }
    });
}
