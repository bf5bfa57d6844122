//! The debugger's panels, beside the preview: Why (not), the selected fish's history,
//! breakpoints and the motivations plot.

pub mod breakpoints_panel;
pub mod history;
pub mod individual;
pub mod plot;
pub mod why_panel;

/// The names of species `species`' motivations, in declaration order.
fn motivation_names(world: &shoal_runtime::World, species: usize) -> Vec<String> {
    world
        .plan(species)
        .species
        .file
        .motivations
        .keys()
        .cloned()
        .collect()
}
