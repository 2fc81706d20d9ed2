"""The Textual application: app, session, messages, screens and widgets."""
