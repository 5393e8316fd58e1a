<?xml version="1.0" encoding="utf-8"?>
<cables default_cable_set="main">
</cables>
