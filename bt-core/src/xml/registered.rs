//! Documents registered with a [`Registry`] for later loads: BT.CPP's
//! `registerBehaviorTreeFromText` / `FromFile` and `createTree(id)`.

use super::document::Document;
use super::Registry;
use crate::{Error, Node};

impl<C: 'static> Registry<C> {
    /// BT.CPP's `registerBehaviorTreeFromText`: keeps the document's trees, so that later
    /// loads may name them as SubTrees and [`Registry::load_registered`] may load them by
    /// ID. Any number of documents may be registered; one whose text is malformed, has an
    /// `<include>`, or repeats a tree ID already registered is refused (a typed error with
    /// its line and column) and leaves the registry as it was.
    ///
    /// ```
    /// use bt_core::{Registry, Status};
    /// let mut registry = Registry::<()>::new();
    /// registry.register_action_fn("Dock", |_: &mut ()| Status::Success);
    /// registry.register_trees(r#"<root BTCPP_format="4">
    ///   <BehaviorTree ID="Docking"><Dock/></BehaviorTree></root>"#)?;
    /// registry.register_trees(r#"<root BTCPP_format="4">
    ///   <BehaviorTree ID="Mission"><Sequence><SubTree ID="Docking"/></Sequence></BehaviorTree>
    /// </root>"#)?;
    /// let mut tree = bt_core::Tree::new(registry.load_registered("Mission")?)?;
    /// assert_eq!(tree.tick(&mut ()), Status::Success);
    /// assert_eq!(registry.registered_trees(), ["Docking", "Mission"]);
    /// // The same ID twice is refused.
    /// assert!(registry.register_trees(r#"<root BTCPP_format="4">
    ///   <BehaviorTree ID="Docking"><Dock/></BehaviorTree></root>"#).is_err());
    /// # Ok::<(), bt_core::Error>(())
    /// ```
    pub fn register_trees(&mut self, xml: &str) -> Result<&mut Self, Error> {
        let texts = self.with_registered(xml)?;
        Document::parse(&texts, true)?;
        self.documents.extend(texts.into_iter().next());
        Ok(self)
    }

    /// BT.CPP's `registerBehaviorTreeFromFile`: [`Registry::register_trees`] for a file and
    /// the files it includes (read as [`Registry::load_file`] reads them).
    pub fn register_trees_file(
        &mut self,
        path: impl AsRef<std::path::Path>,
    ) -> Result<&mut Self, Error> {
        let mut texts = super::document::read_with_includes(path.as_ref(), self.root.as_deref())?;
        let added = texts.len();
        texts.extend(self.documents.iter().cloned());
        Document::parse(&texts, false)?;
        texts.truncate(added);
        self.documents.extend(texts);
        Ok(self)
    }

    /// BT.CPP's `createTree(id)`: the registered tree `tree_id`, its SubTrees resolved
    /// among every registered document.
    pub fn load_registered(&self, tree_id: &str) -> Result<Node<C>, Error> {
        if self.documents.is_empty() {
            return Err(Error::InvalidXml {
                line: 0,
                column: 0,
                message: format!("no document is registered, so no tree \"{tree_id}\""),
            });
        }
        self.load_from(&Document::parse(&self.documents, false)?, Some(tree_id))
    }

    /// The IDs of the registered trees, sorted.
    pub fn registered_trees(&self) -> Vec<String> {
        match Document::parse(&self.documents, false) {
            Ok(doc) => doc.ids().into_iter().map(str::to_string).collect(),
            Err(_) => Vec::new(),
        }
    }
}
