# owned by its area; filled in as it lands
