//! Timestamp query pools.

use super::{Context, Error};
use ash::vk;
use std::sync::Arc;

pub struct Timestamps {
    ctx: Arc<Context>,
    pub pool: vk::QueryPool,
    pub count: u32,
}

impl Timestamps {
    pub fn new(ctx: &Arc<Context>, name: &str, count: u32) -> Result<Timestamps, Error> {
        let info = vk::QueryPoolCreateInfo::default().query_type(vk::QueryType::TIMESTAMP).query_count(count.max(1));
        let pool = unsafe { ctx.device.create_query_pool(&info, None) }.map_err(Error::vk("vkCreateQueryPool"))?;
        ctx.created(pool, name);
        Ok(Timestamps { ctx: ctx.clone(), pool, count: count.max(1) })
    }

    /// Record the reset of every query; must precede the first write.
    pub fn reset(&self, cmd: vk::CommandBuffer) {
        unsafe { self.ctx.device.cmd_reset_query_pool(cmd, self.pool, 0, self.count) };
    }

    pub fn write(&self, cmd: vk::CommandBuffer, stage: vk::PipelineStageFlags2, index: u32) {
        unsafe { self.ctx.device.cmd_write_timestamp2(cmd, stage, self.pool, index) };
    }

    /// Read the first `n` results in nanoseconds (waits for them).
    pub fn read_ns(&self, n: u32) -> Result<Vec<f64>, Error> {
        let mut ticks = vec![0u64; n as usize];
        if n > 0 {
            unsafe {
                self.ctx.device.get_query_pool_results(
                    self.pool,
                    0,
                    &mut ticks,
                    vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT,
                )
            }
            .map_err(Error::vk("vkGetQueryPoolResults"))?;
        }
        let period = self.ctx.info.timestamp_period_ns as f64;
        Ok(ticks.into_iter().map(|t| t as f64 * period).collect())
    }
}

impl Drop for Timestamps {
    fn drop(&mut self) {
        unsafe { self.ctx.device.destroy_query_pool(self.pool, None) };
    }
}
