//! How the window is shared: the forms on the left, the state graph in the middle, the
//! preview and its debugger on the right. The shares are fractions of the window, so a
//! 1000×650 laptop window and a 1920×1080 one both give the graph and the preview room.

/// Which of the graph and the preview gets the larger part of the window.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Split {
    /// The graph large, the preview beside it.
    Graph,
    /// Graph and preview half and half.
    #[default]
    Even,
    /// The preview large, for watching the fish.
    Preview,
}

/// The narrowest the graph, and the preview, are made.
const MIN_PANE: f32 = 220.0;

impl Split {
    /// Every split, in the order the toolbar offers them.
    pub const ALL: [Self; 3] = [Self::Graph, Self::Even, Self::Preview];

    /// Its name in the toolbar.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::Graph => "Graph",
            Self::Even => "Both",
            Self::Preview => "Preview",
        }
    }

    /// The share of the window beside the forms that the preview takes.
    fn preview_share(self) -> f32 {
        match self {
            Self::Graph => 0.36,
            Self::Even => 0.5,
            Self::Preview => 0.7,
        }
    }

    /// The width of the forms panel in a window `width` wide.
    #[must_use]
    pub fn forms_width(width: f32) -> f32 {
        (width * 0.2).clamp(190.0, 300.0)
    }

    /// The preview panel's width in a window `width` wide, and the range a drag may
    /// take it to (the graph keeps at least 220 points).
    #[must_use]
    pub fn preview_width(self, width: f32) -> (f32, std::ops::RangeInclusive<f32>) {
        let rest = (width - Self::forms_width(width)).max(2.0 * MIN_PANE);
        let wanted = rest * self.preview_share();
        (wanted, MIN_PANE..=rest - MIN_PANE)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn graph_and_preview_both_get_room_in_a_small_and_a_large_window() {
        for width in [1000.0, 1920.0] {
            for split in Split::ALL {
                let forms = Split::forms_width(width);
                let (preview, range) = split.preview_width(width);
                let graph = width - forms - preview;
                assert!(range.contains(&preview), "{split:?} at {width}");
                assert!(
                    graph >= MIN_PANE && preview >= MIN_PANE,
                    "{split:?} at {width}"
                );
            }
            let even = Split::Even.preview_width(width).0;
            assert!(Split::Preview.preview_width(width).0 > even);
            assert!(Split::Graph.preview_width(width).0 < even);
        }
    }
}
